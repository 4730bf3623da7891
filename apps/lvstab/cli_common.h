// lvstab CLI — helpers shared by the subcommands.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace lvstab::cli {

/// Adds the positional MODEL argument (a vehicle file that must exist).
inline CLI::Option* addModelArgument(CLI::App& command, std::string& model_path) {
  return command.add_option("MODEL", model_path, "vehicle model file (.yaml or .json)")
      ->required()
      ->check(CLI::ExistingFile);
}

/// Formats a double for tables: fixed with `digits` decimals, or scientific when the
/// magnitude is outside [1e-3, 1e7).
std::string formatNumber(double value, int digits = 4);

/// The flight times of `--sweep T0:DT:T1` (T0, T0 + DT, ... up to T1); InputError when the
/// text is not three numbers with DT > 0 and T1 >= T0, or gives more than 100000 times.
std::vector<double> parseTimeSweep(const std::string& text);

}  // namespace lvstab::cli
