// lvstab check MODEL — validate a vehicle file and print a summary of what it contains.
#include <iostream>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/model/vehicle.h"

namespace {

const bool kRegistered = lvstab::cli::registerCommand(
    {"check", 10, [](CLI::App& app) -> lvstab::cli::CommandRunner {
       CLI::App* command = app.add_subcommand(
           "check",
           "Validate a vehicle model file (every section, cross-references, effective-mass "
           "consistency) and print a summary");
       auto model_path = std::make_shared<std::string>();
       lvstab::cli::addModelArgument(*command, *model_path);
       return [model_path]() -> int {
         const lvstab::model::Vehicle vehicle = lvstab::model::loadVehicle(*model_path);
         std::cout << *model_path << ": valid\n" << lvstab::model::summarize(vehicle);
         return lvstab::cli::kExitOk;
       };
     }});

}  // namespace
