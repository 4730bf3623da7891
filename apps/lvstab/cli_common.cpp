#include "cli_common.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/io/atomic_file.h"
#include "lvstab/pogo/sweep.h"
#include "lvstab/report/json.h"
#include "lvstab/report/text.h"

namespace lvstab::cli {

namespace {
/// The number in `text`, or nullopt unless the whole text is a finite number.
std::optional<double> finiteValue(const std::string& text) {
  try {
    std::size_t used = 0;
    const double value = std::stod(text, &used);
    if (used == text.size() && std::isfinite(value)) return value;
  } catch (const std::exception&) {
  }
  return std::nullopt;
}
}  // namespace

const CLI::Validator kFiniteNumber(
    [](std::string& text) -> std::string {
      if (finiteValue(text)) return {};
      return "expected a finite number, found '" + text + "'";
    },
    "FINITE", "finite number");

CLI::Validator finiteRange(double min, double max, bool min_exclusive) {
  const std::string range = fmt::format("{}{:g}, {:g}]", min_exclusive ? "(" : "[", min, max);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const std::optional<double> value = finiteValue(text);
        const bool above = value && (min_exclusive ? *value > min : *value >= min);
        if (above && *value <= max) return {};
        return "expected a finite number in " + range + ", found '" + text + "'";
      },
      "NUMBER in " + range, "finite range");
}

std::string formatNumber(double value, int digits) { return report::formatNumber(value, digits); }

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
  if (std::floor((parts[2] - parts[0]) / parts[1]) + 1.0 > pogo::kMaxSweepTimes) {
    throw InputError(fmt::format("--sweep: more than {} flight times", pogo::kMaxSweepTimes));
  }
  // The library's grid: the Python module's sweeps (lvstab.pogo_sweep) give the same times.
  return pogo::sweepTimes(parts[0], parts[1], parts[2]);
}

void RunOutputs::declare(std::string_view option, const std::string& path) {
  if (path.empty()) return;
  try {
    io::requireWritable(path);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{} {}: {}", option, path, e.what()));
  }
  declared_.push_back(path);
}

void RunOutputs::stage(const std::string& path, std::string contents) {
  if (std::find(declared_.begin(), declared_.end(), path) == declared_.end()) {
    throw InternalError("output '" + path + "' staged without being declared");
  }
  staged_.emplace_back(path, std::move(contents));
}

void RunOutputs::stageJson(const std::string& path, const nlohmann::json& value) {
  report::requireFiniteNumbers(value);
  stage(path, report::jsonText(value) + "\n");
}

std::vector<std::string> RunOutputs::commit() {
  io::writeFilesAtomically(staged_);
  std::vector<std::string> written;
  for (const auto& file : staged_) written.push_back(file.first.string());
  staged_.clear();
  return written;
}

}  // namespace lvstab::cli
