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

}  // namespace lvstab::cli
