// lvstab CLI — subcommands register themselves here.
//
// Each file in apps/lvstab/commands/ defines one subcommand:
//
//   namespace {
//   const bool kRegistered = lvstab::cli::registerCommand(
//       {"modes", 20, [](CLI::App& app) { ...; return [=]() -> int { ... }; }});
//   }
//
// `setup` adds the subcommand and its options to `app` and returns the function that runs
// it once the command line is parsed (its return value is the exit code). `order` sorts
// the commands in --help.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace lvstab::cli {

using CommandRunner = std::function<int()>;

struct CommandSpec {
  std::string name;
  int order = 100;
  /// Adds `app.add_subcommand(name, ...)` with its options; returns the runner.
  std::function<CommandRunner(CLI::App& app)> setup;
};

/// Adds a command to the registry; returns true (for static initialisation).
bool registerCommand(CommandSpec spec);
/// Every registered command, sorted by order then name.
std::vector<CommandSpec> registeredCommands();

/// Adds every registered command to `app` and returns the runner of each subcommand. Every
/// option shows its default in --help (the value of its variable when the command line does
/// not give it, CLI11 always_capture_default), except required options, whose variable's
/// initial value is never used.
std::map<CLI::App*, CommandRunner> addRegisteredCommands(CLI::App& app);

/// Exit codes of the program.
inline constexpr int kExitOk = 0;
inline constexpr int kExitInputError = 1;        ///< invalid model file or argument
inline constexpr int kExitUsage = 2;             ///< bad command line (CLI11)
inline constexpr int kExitNumericalFailure = 3;  ///< a solver did not reach its goal
inline constexpr int kExitInternalError = 4;     ///< a bug in lvstab

}  // namespace lvstab::cli
