#include "command_registry.h"

#include <algorithm>
#include <utility>

namespace lvstab::cli {

namespace {
std::vector<CommandSpec>& registry() {
  static std::vector<CommandSpec> commands;
  return commands;
}
}  // namespace

bool registerCommand(CommandSpec spec) {
  registry().push_back(std::move(spec));
  return true;
}

std::vector<CommandSpec> registeredCommands() {
  std::vector<CommandSpec> commands = registry();
  std::sort(commands.begin(), commands.end(), [](const CommandSpec& a, const CommandSpec& b) {
    return a.order != b.order ? a.order < b.order : a.name < b.name;
  });
  return commands;
}

CommandResult done() { return {}; }

CommandResult finished(Status status, Verdict verdict, std::string verdict_reason) {
  CommandResult result;
  result.status = std::move(status);
  result.verdict = verdict;
  result.verdict_reason = std::move(verdict_reason);
  return result;
}

int exitCode(const CommandResult& result) {
  const StatusCode code = result.status.code();
  if (code != StatusCode::kOk && code != StatusCode::kWarning) return kExitNumericalFailure;
  if (result.gate_on_verdict && result.verdict == Verdict::kUnstable) return kExitUnstable;
  return kExitOk;
}

std::string exitMessage(const std::string& command, const CommandResult& result) {
  const StatusCode code = result.status.code();
  if (code != StatusCode::kOk && code != StatusCode::kWarning) {
    return "lvstab " + command + ": " + result.status.briefReport() +
           (result.status.isUsable() ? "" : " (the result is not usable)");
  }
  if (result.gate_on_verdict && result.verdict == Verdict::kUnstable) {
    return "lvstab " + command + ": --fail-on-unstable: " +
           (result.verdict_reason.empty() ? std::string("unstable") : result.verdict_reason);
  }
  return {};
}

void addFailOnUnstable(CLI::App& command, bool& flag) {
  command.add_flag("--fail-on-unstable", flag,
                   "exit 5 when the analysis is complete and the vehicle is unstable or a "
                   "requirement fails (default: off, exit 0)");
}

std::map<CLI::App*, CommandRunner> addRegisteredCommands(CLI::App& app) {
  app.option_defaults()->always_capture_default();
  std::map<CLI::App*, CommandRunner> runners;
  for (const CommandSpec& spec : registeredCommands()) {
    const std::size_t before = app.get_subcommands({}).size();
    CommandRunner runner = spec.setup(app);
    const std::vector<CLI::App*> subs = app.get_subcommands({});
    if (subs.size() == before + 1) runners[subs.back()] = std::move(runner);
  }
  for (CLI::App* sub : app.get_subcommands({})) {
    for (CLI::Option* option : sub->get_options()) {
      // A required option's initial value is never used; an empty list is no default.
      if (option->get_required() || option->get_default_str() == "[]") option->default_str("");
    }
  }
  return runners;
}

}  // namespace lvstab::cli
