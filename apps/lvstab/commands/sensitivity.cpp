// lvstab sensitivity MODEL — ds/dp of every band root for every (or each named) parameter.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/io/atomic_file.h"
#include "lvstab/report/json.h"
#include "lvstab/report/sensitivity_json.h"
#include "lvstab/uncertainty/sensitivity.h"

namespace {

using lvstab::uncertainty::ParameterSensitivity;
using lvstab::uncertainty::RootSensitivities;
using lvstab::uncertainty::SensitivityResult;

constexpr std::size_t kTableRows = 12;  ///< ranked rows per root in the table

void printTable(const SensitivityResult& result) {
  for (const RootSensitivities& rs : result.roots) {
    fmt::print("root {:.3f} Hz, damping ratio {:.5f} (s = {:.4f} {:+.4f}j)\n",
               rs.root.frequencyHz(), rs.root.dampingRatio(), rs.root.s.real(), rs.root.s.imag());
    fmt::print("  {:<48} {:>12} {:>13} {:>13} {:>13}\n", "parameter", "value", "p dzeta/dp",
               "p df/dp [Hz]", "dzeta/dp");
    std::size_t shown = 0;
    for (std::size_t k : rs.ranking()) {
      if (shown++ == kTableRows) break;
      const ParameterSensitivity& p = rs.parameters[k];
      if (!p.ok) {
        fmt::print("  {:<48} {:>12}  (not differentiable: {})\n", p.path,
                   lvstab::cli::formatNumber(p.value), p.message);
        continue;
      }
      fmt::print("  {:<48} {:>12} {:>13.4e} {:>13.4e} {:>13.4e}\n", p.path,
                 lvstab::cli::formatNumber(p.value), p.normalized, p.value * p.dfreq_dp,
                 p.dzeta_dp);
    }
  }
}

const bool kRegistered = lvstab::cli::registerCommand(
    {"sensitivity", 45, [](CLI::App& app) -> lvstab::cli::CommandRunner {
       CLI::App* command = app.add_subcommand(
           "sensitivity",
           "Derivatives of every band POGO root (damping ratio, frequency) with respect to the "
           "model's parameters, from the null vectors of the exact T(s)");
       auto model_path = std::make_shared<std::string>();
       auto paths = std::make_shared<std::vector<std::string>>();
       auto json_path = std::make_shared<std::string>();
       lvstab::cli::addModelArgument(*command, *model_path);
       command->add_option("--parameter", *paths,
                           "field path of a parameter (repeatable; default: every numeric one)");
       command->add_option("--json", *json_path, "write the sensitivities as JSON");
       return [=]() {
         const lvstab::uncertainty::ModelDocument doc =
             lvstab::uncertainty::ModelDocument::load(*model_path);
         const SensitivityResult result = lvstab::uncertainty::sensitivities(doc, *paths);
         printTable(result);
         if (!json_path->empty()) {
           lvstab::io::writeFileAtomically(
               *json_path,
               lvstab::report::jsonText(lvstab::report::sensitivityJson(result)) + "\n");
         }
         return lvstab::cli::done();
       };
     }});

}  // namespace
