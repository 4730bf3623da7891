// lvstab modes MODEL [--fmax HZ] [--json FILE] [--shapes [--shape-modes N]] [--csv FILE]
//
// Undamped normal modes of the free–free structure of a vehicle model: a table (index,
// frequency in Hz, generalized mass normalised to unit maximum displacement, rigid/elastic) and
// optionally a JSON file {"modes": [{"frequency_hz", "omega_rad_s", "generalized_mass", "rigid"}]}
// written whole or not at all. Exit 0 on success, 1 on bad input, 3 when the eigensolver did not
// reach its goal (then no JSON file is written).
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/io/atomic_file.h"
#include "lvstab/io/csv.h"
#include "lvstab/model/analyses.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/report/json.h"
#include "lvstab/report/modes_csv.h"
#include "lvstab/report/modes_json.h"
#include "lvstab/report/table.h"
#include "lvstab/structure/modal_analysis.h"

namespace lvstab::cli {
namespace {

struct ModesArguments {
  std::string model_path;
  double fmax_hz = std::numeric_limits<double>::infinity();
  std::string json_path;
  bool shapes = false;
  int shape_modes = 6;
  std::string csv_path;
};

/// Mode shapes as reported: mass-normalised (Phi^T M Phi = I, units kg^-1/2), the sign chosen
/// so that the largest-magnitude entry of each shape is positive.
MatrixXd reportedShapes(const structure::ModalResult& modes) {
  MatrixXd shapes = modes.shapes;
  for (Eigen::Index k = 0; k < shapes.cols(); ++k) {
    Eigen::Index at = 0;
    shapes.col(k).cwiseAbs().maxCoeff(&at);
    if (shapes(at, k) < 0.0) shapes.col(k) *= -1.0;
  }
  return shapes;
}

void printShapes(const structure::StructuralModel& model, const MatrixXd& shapes, int count) {
  const Eigen::Index shown = std::min<Eigen::Index>(count, shapes.cols());
  std::vector<std::string> header = {"DOF"};
  std::vector<report::Align> align = {report::Align::kLeft};
  for (Eigen::Index k = 0; k < shown; ++k) {
    header.push_back(fmt::format("mode {}", k + 1));
    align.push_back(report::Align::kRight);
  }
  report::Table table(header, align);
  for (Eigen::Index i = 0; i < shapes.rows(); ++i) {
    std::vector<report::Cell> row = {model.dofLabels()[static_cast<std::size_t>(i)]};
    for (Eigen::Index k = 0; k < shown; ++k) row.emplace_back(report::Number{shapes(i, k), 4});
    table.addRow(std::move(row));
  }
  std::cout << "\nMode shapes (mass-normalised: Phi^T M Phi = I, kg^-1/2; largest entry "
               "positive), first "
            << shown << " of " << shapes.cols() << " modes:\n"
            << table.render();
}

CommandResult runModes(const ModesArguments& args) {
  RunOutputs outputs;
  outputs.declare("--json", args.json_path);
  outputs.declare("--csv", args.csv_path);
  const model::Vehicle vehicle = model::loadVehicle(args.model_path);
  const structure::ModalResult modes = model::structuralModes(vehicle, args.fmax_hz);
  const structure::StructuralModel& structure_model = *vehicle.structure;

  std::cout << fmt::format("Structure: {} DOFs, rigid-body mass {} kg, damping {}\n",
                           structure_model.size(), formatNumber(structure_model.rigidBodyMass(), 1),
                           structure_model.damping().describe());
  std::cout << modes.briefReport() << "\n\n";
  report::Table table(
      {"index", "frequency (Hz)", "generalized mass (kg)", "type"},
      {report::Align::kRight, report::Align::kRight, report::Align::kRight, report::Align::kLeft});
  for (Eigen::Index k = 0; k < modes.size(); ++k) {
    const bool rigid = modes.rigid[static_cast<std::size_t>(k)];
    table.addRow({std::to_string(k + 1), report::Number{modes.frequency_hz(k), 4},
                  report::Number{modes.generalized_mass_kg(k), 4}, rigid ? "rigid" : "elastic"});
  }
  std::cout << table.render();
  std::cout << "(generalized mass of each mode shape scaled to a unit maximum displacement)\n";
  const MatrixXd shapes = reportedShapes(modes);
  if (args.shapes) printShapes(structure_model, shapes, args.shape_modes);

  if (!modes.ok()) {
    std::cerr << modes.fullReport();
    return finished(modes.outcome());
  }
  if (!args.json_path.empty()) {
    nlohmann::json out = report::modesJson(structure_model, modes, args.shapes ? &shapes : nullptr);
    out["model"] = args.model_path;
    if (std::isfinite(args.fmax_hz)) out["cutoff_frequency_hz"] = args.fmax_hz;
    outputs.stageJson(args.json_path, out);
  }
  if (!args.csv_path.empty()) {
    outputs.stage(args.csv_path, report::modeShapesCsv(structure_model, shapes));
  }
  for (const std::string& path : outputs.commit()) std::cout << "wrote " << path << "\n";
  return done();
}

const bool kRegistered = registerCommand(
    {"modes", 20, [](CLI::App& app) -> CommandRunner {
       auto args = std::make_shared<ModesArguments>();
       CLI::App* command = app.add_subcommand(
           "modes",
           "undamped normal modes of the free-free structure (frequency, generalized "
           "mass, rigid/elastic)");
       addModelArgument(*command, args->model_path);
       command
           ->add_option("--fmax", args->fmax_hz,
                        "keep the modes up to this frequency (Hz; default: every mode)")
           ->default_str("")  // infinity: not a value the option accepts
           ->check(CLI::Validator(
               [](std::string& text) -> std::string {
                 double value = 0.0;
                 try {
                   std::size_t used = 0;
                   value = std::stod(text, &used);
                   if (used != text.size()) value = -1.0;
                 } catch (const std::exception&) {
                   value = -1.0;
                 }
                 if (!(value > 0.0) || !std::isfinite(value)) {
                   return "expected a positive frequency in Hz, found '" + text + "'";
                 }
                 return {};
               },
               "HZ > 0"));
       command->add_option("--json", args->json_path, "also write the modes to this JSON file");
       command->add_flag("--shapes", args->shapes,
                         "print the mode shapes at every DOF (and add them to the JSON)");
       command
           ->add_option("--shape-modes", args->shape_modes,
                        "number of modes in the printed shape table (default 6)")
           ->check(CLI::Range(1, 1000));
       command->add_option("--csv", args->csv_path,
                           "write every mode shape to this CSV file (one row per DOF)");
       return [args]() { return runModes(*args); };
     }});

}  // namespace
}  // namespace lvstab::cli
