// lvstab pogo — roots, bands, classification.
#include "lvstab/pogo/root.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "root_internal.h"

namespace lvstab::pogo {

double Band::omegaMin() const { return radPerSecondFromHz(fmin_hz); }
double Band::omegaMax() const { return radPerSecondFromHz(fmax_hz); }
double Band::decayLimit() const { return decay_limit_rad_s > 0.0 ? decay_limit_rad_s : omegaMax(); }

void Band::validate() const {
  if (!(std::isfinite(fmin_hz) && fmin_hz > 0.0)) {
    throw InputError(
        fmt::format("pogo option fmin: expected a positive frequency in Hz, found {}", fmin_hz));
  }
  if (!(std::isfinite(fmax_hz) && fmax_hz > fmin_hz)) {
    throw InputError(
        fmt::format("pogo option fmax: expected a frequency in Hz above fmin = {}, found {}",
                    fmin_hz, fmax_hz));
  }
  if (!std::isfinite(decay_limit_rad_s) || decay_limit_rad_s < 0.0) {
    throw InputError(
        fmt::format("pogo option decay_limit: expected >= 0 rad/s (0: 2 pi fmax), found {}",
                    decay_limit_rad_s));
  }
  if (!(std::isfinite(rigid_body_hz) && rigid_body_hz > 0.0 && rigid_body_hz < fmin_hz)) {
    throw InputError(fmt::format(
        "pogo option rigid_body_hz: expected a positive frequency below fmin = {}, found {}",
        fmin_hz, rigid_body_hz));
  }
  if (!(std::isfinite(near_zero_relative) && near_zero_relative > 0.0 &&
        near_zero_relative < 1e-2)) {
    throw InputError(
        fmt::format("pogo option near_zero_relative: expected a number in (0, 0.01), found {}",
                    near_zero_relative));
  }
}

double Root::frequencyHz() const { return hzFromRadPerSecond(std::abs(s.imag())); }
double Root::dampingRatio() const {
  const double m = std::abs(s);
  return m > 0.0 ? -s.real() / m : 0.0;
}

RootKind classify(Complex s, const Band& band) {
  const double m = std::abs(s);
  if (m < band.nearZeroRadius()) return RootKind::kRigidBody;
  if (std::abs(s.imag()) <= 1e-9 * m) return RootKind::kReal;
  const double w = std::abs(s.imag());
  if (w >= band.omegaMin() && w <= band.omegaMax() && std::abs(s.real()) <= band.decayLimit()) {
    return RootKind::kBand;
  }
  return RootKind::kOutsideBand;
}

void sortRoots(std::vector<Root>& roots) {
  std::stable_sort(roots.begin(), roots.end(), [](const Root& a, const Root& b) {
    if (a.kind != b.kind) return static_cast<int>(a.kind) < static_cast<int>(b.kind);
    if (a.kind == RootKind::kReal || a.kind == RootKind::kRigidBody) {
      return a.s.real() > b.s.real();
    }
    return std::abs(a.s.imag()) < std::abs(b.s.imag());
  });
}

const char* toString(RootKind kind) {
  switch (kind) {
    case RootKind::kBand:
      return "band";
    case RootKind::kOutsideBand:
      return "outside band";
    case RootKind::kReal:
      return "real";
    case RootKind::kRigidBody:
      return "rigid body";
  }
  return "?";
}

int listedMultiplicity(const std::vector<Root>& roots, std::size_t i) {
  std::size_t j = i + 1;
  while (j < roots.size() && roots[j].s == roots[i].s) ++j;
  return static_cast<int>(j - i);
}

}  // namespace lvstab::pogo
