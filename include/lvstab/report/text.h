// lvstab — numbers in running text, shared by the command line and the report writers.
#pragma once

#include <string>

namespace lvstab::report {

/// Fixed notation for magnitudes in [kTextFixedMin, kTextFixedMax) and 0; scientific otherwise.
inline constexpr double kTextFixedMin = 1e-3;
inline constexpr double kTextFixedMax = 1e7;

/// One number in running text (not in a table column, see report::NumberFormat): `digits`
/// decimals in fixed or scientific notation (above), "n/a" for NaN and infinity.
std::string formatNumber(double value, int digits = 4);

}  // namespace lvstab::report
