// lvstab CLI — helpers shared by the subcommands.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace lvstab::cli {

/// Adds the positional MODEL argument. A missing file is reported when the command runs,
/// as a model-file problem (exit 1), not as a command-line error.
inline CLI::Option* addModelArgument(CLI::App& command, std::string& model_path) {
  return command.add_option("MODEL", model_path, "vehicle model file (.yaml or .json)")->required();
}

/// CLI11 validator for options that must be finite numbers (rejects nan, inf).
extern const CLI::Validator kFiniteNumber;

/// CLI11 validator: a finite number in [min, max], or (min, max] when `min_exclusive`; the
/// message prints the bounds with %g (never 300 digits).
CLI::Validator finiteRange(double min, double max, bool min_exclusive = false);

/// Formats a double for tables: fixed with `digits` decimals, or scientific when the
/// magnitude is outside [1e-3, 1e7).
std::string formatNumber(double value, int digits = 4);

/// The flight times of `--sweep T0:DT:T1` (pogo::sweepTimes: T0, T0 + DT, ... up to T1);
/// InputError when the text is not three numbers with DT > 0 and T1 >= T0, or gives more
/// than 100000 times.
std::vector<double> parseTimeSweep(const std::string& text);

/// The files one run writes, all or none. A command declares every target before the
/// computation (so that an unwritable path is found at once, before minutes of work),
/// stages the contents as they are produced, and commits at the end: either every file is
/// written or none is (see io::writeFilesAtomically).
class RunOutputs {
 public:
  /// Declares a target given by `option` (nothing when `path` is empty) and checks that it
  /// can be written; throws InputError naming the option and the path otherwise.
  void declare(std::string_view option, const std::string& path);
  /// Stages the contents of a declared target.
  void stage(const std::string& path, std::string contents);
  /// Stages a JSON document; throws InternalError on a non-finite number (strict JSON).
  void stageJson(const std::string& path, const nlohmann::json& value);
  /// Writes every staged file, all or none, and returns their paths in staging order.
  std::vector<std::string> commit();

 private:
  std::vector<std::string> declared_;
  std::vector<std::pair<std::filesystem::path, std::string>> staged_;
};

}  // namespace lvstab::cli
