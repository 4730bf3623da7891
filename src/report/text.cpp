#include "lvstab/report/text.h"

#include <cmath>

#include <fmt/format.h>

namespace lvstab::report {

std::string formatNumber(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  const double magnitude = std::abs(value);
  if (magnitude != 0.0 && (magnitude < kTextFixedMin || magnitude >= kTextFixedMax)) {
    return fmt::format("{:.{}e}", value, digits);
  }
  return fmt::format("{:.{}f}", value, digits);
}

}  // namespace lvstab::report
