// lvstab CLI — subcommands register themselves here.
//
// Each file in apps/lvstab/commands/ defines one subcommand:
//
//   namespace {
//   const bool kRegistered = lvstab::cli::registerCommand(
//       {"modes", 20, [](CLI::App& app) { ...; return [=]() { return CommandResult{...}; }; }});
//   }
//
// `setup` adds the subcommand and its options to `app` and returns the function that runs
// it once the command line is parsed. The runner returns a CommandResult: the shared status
// of its analysis (lvstab/core/status.h) and, for commands that judge stability, the
// verdict. main() turns it into the exit code with exitCode() — the one place where
// statuses become exit codes. `order` sorts the commands in --help.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lvstab/core/status.h"

namespace lvstab::cli {

/// A stability verdict: none (the command judges nothing), stable, or unstable (the vehicle
/// is unstable or a requirement of the model file fails).
enum class Verdict { kNone, kStable, kUnstable };

struct CommandResult {
  Status status;                     ///< of the analysis; not usable -> exit 3
  Verdict verdict = Verdict::kNone;  ///< with gate_on_verdict: unstable -> exit 5
  bool gate_on_verdict = false;      ///< --fail-on-unstable was given
  std::string verdict_reason;        ///< "closed loop unstable at t = 70 s", ...
};

/// A command that ran to its end with nothing to judge (check, impedance, ...).
CommandResult done();
/// The status of one analysis, with the verdict when the command judges stability.
CommandResult finished(Status status, Verdict verdict = Verdict::kNone,
                       std::string verdict_reason = {});

using CommandRunner = std::function<CommandResult()>;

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
inline constexpr int kExitUnstable = 5;          ///< --fail-on-unstable: complete, and unstable

/// The exit code of a finished command: 3 when the status is not ok or a warning (the
/// analysis is not usable, or usable but not what was asked), else 5 when the command was
/// gated on its verdict and the verdict is unstable, else 0.
int exitCode(const CommandResult& result);
/// What main() prints on stderr for `result` (empty when nothing): the status when it is
/// not ok, the verdict when it gates the exit code.
std::string exitMessage(const std::string& command, const CommandResult& result);

/// Adds --fail-on-unstable to a command that gives a verdict.
void addFailOnUnstable(CLI::App& command, bool& flag);

}  // namespace lvstab::cli
