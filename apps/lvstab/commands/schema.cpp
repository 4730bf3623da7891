// lvstab schema [--output F] — the JSON Schema (draft 2020-12) of the model file.
//
// Generated from the tables the reader validates with (io::modelSchemaJson); the shipped copy
// is schema/lvstab-model.schema.json (regenerate it with scripts/update-schema.sh).
#include <iostream>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/io/schema.h"

namespace {

using namespace lvstab;

const bool kRegistered = cli::registerCommand(
    {"schema", 80, [](CLI::App& app) -> cli::CommandRunner {
       CLI::App* command = app.add_subcommand(
           "schema",
           "Print the JSON Schema (draft 2020-12) of the model file, for editors "
           "(docs/schema.md)");
       auto output = std::make_shared<std::string>();
       command->add_option("--output,-o", *output,
                           "write the schema to this file instead of standard output "
                           "(default: standard output)");
       return [output]() {
         cli::RunOutputs outputs;
         outputs.declare("--output", *output);
         const std::string schema = io::modelSchemaJson();
         if (output->empty()) {
           std::cout << schema;
           return cli::done();
         }
         outputs.stage(*output, schema);
         for (const std::string& path : outputs.commit()) std::cout << "wrote " << path << "\n";
         return cli::done();
       };
     }});

}  // namespace
