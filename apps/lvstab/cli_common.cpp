#include "cli_common.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::cli {

std::string formatNumber(double value, int digits) {
  if (!std::isfinite(value)) return "n/a";
  const double magnitude = std::abs(value);
  if (magnitude != 0.0 && (magnitude < 1e-3 || magnitude >= 1e7)) {
    return fmt::format("{:.{}e}", value, digits);
  }
  return fmt::format("{:.{}f}", value, digits);
}

std::vector<double> parseTimeSweep(const std::string& text) {
  std::vector<double> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':')) {
    try {
      std::size_t used = 0;
      parts.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw InputError(fmt::format("--sweep: expected T0:DT:T1 (numbers), found `{}`", text));
    }
  }
  if (parts.size() != 3 || !(parts[1] > 0.0) || !(parts[2] >= parts[0]) ||
      !std::isfinite(parts[0]) || !std::isfinite(parts[2])) {
    throw InputError(
        fmt::format("--sweep: expected T0:DT:T1 with DT > 0 and T1 >= T0, found `{}`", text));
  }
  std::vector<double> times;
  const double n = std::floor((parts[2] - parts[0]) / parts[1] + 1e-9);
  if (n > 100000) throw InputError("--sweep: more than 100000 flight times");
  for (int i = 0; i <= static_cast<int>(n); ++i) times.push_back(parts[0] + i * parts[1]);
  return times;
}

}  // namespace lvstab::cli
