#include "cli_common.h"

#include <cmath>

#include <fmt/format.h>

namespace lvstab::cli {

std::string formatNumber(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  const double magnitude = std::abs(value);
  if (magnitude != 0.0 && (magnitude < 1e-3 || magnitude >= 1e7)) {
    return fmt::format("{:.{}e}", value, digits);
  }
  return fmt::format("{:.{}f}", value, digits);
}

}  // namespace lvstab::cli
