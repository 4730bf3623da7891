#include "command_registry.h"

#include <algorithm>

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
