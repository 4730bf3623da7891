// lvstab — small numerical helpers and constants.
#pragma once

#include <cmath>
#include <numbers>

namespace lvstab {

inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Hz -> rad/s.
constexpr double radPerSecondFromHz(double frequency_hz) { return kTwoPi * frequency_hz; }
/// rad/s -> Hz.
constexpr double hzFromRadPerSecond(double omega_rad_s) { return omega_rad_s / kTwoPi; }

/// True when every value is finite (no NaN, no infinity).
inline bool allFinite(double value) { return std::isfinite(value); }

}  // namespace lvstab
