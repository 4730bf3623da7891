// lvstab — command-line program. See README.md for the command reference.
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/version.h"

int main(int argc, char** argv) {
  using namespace lvstab;
  CLI::App app{
      "lvstab — coupled dynamics and stability of liquid launch vehicles:\n"
      "POGO (structure-propulsion coupling) and short-period (attitude) dynamics.",
      "lvstab"};
  app.set_version_flag("--version", std::string("lvstab ") + kVersion);
  app.require_subcommand(1);
  app.fallthrough(false);

  const std::map<CLI::App*, cli::CommandRunner> runners = cli::addRegisteredCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitUsage;
  }

  try {
    for (CLI::App* sub : app.get_subcommands()) {
      auto it = runners.find(sub);
      if (it == runners.end()) continue;
      const cli::CommandResult result = it->second();
      const std::string message = cli::exitMessage(sub->get_name(), result);
      if (!message.empty()) std::cerr << message << "\n";
      return cli::exitCode(result);
    }
    std::cerr << "lvstab: error: no command given (see lvstab --help)\n";
    return cli::kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "lvstab: error: " << e.what() << "\n";
    return cli::kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "lvstab: internal error: " << e.what()
              << "\n(this is a bug in lvstab; please report it with the model file)\n";
    return cli::kExitInternalError;
  }
}
