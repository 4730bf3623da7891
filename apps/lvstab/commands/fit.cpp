// lvstab fit — rational fit (vector fitting) of a sampled frequency response in a CSV file.
//
//   lvstab fit DATA.csv [--order N | --tolerance TOL [--max-order M]]
//                       [--asymptote none|D|DE] [--json FILE]
//
// DATA.csv: a header, then rows `frequency_hz, re_1, im_1, re_2, im_2, ...` (one pair per
// matrix entry). --order fits exactly N common poles; --tolerance (default 1e-3) searches
// the smallest order whose relative RMS error meets TOL (fit::selectOrder).
//
// Exit codes: 0 for a usable model (its error settled; the reported residues keep the
// accuracy the solve claims) and, with --tolerance, the target met; 3 (numerical failure)
// when the model is not usable (error still improving at the iteration cap, or accuracy lost
// to conditioning) or the tolerance was missed (e.g. a noise floor) — the model found is
// still printed and written; 1 for bad input (no file written).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "lvstab/fit.h"
#include "lvstab/fit/response_csv.h"
#include "lvstab/io/csv.h"
#include "lvstab/report/fit_json.h"
#include "lvstab/report/json.h"
#include "lvstab/report/table.h"

namespace {

using namespace lvstab;
using nlohmann::json;

struct FitArgs {
  std::string data;
  int order = 0;
  double tolerance = 1e-3;
  int max_order = 60;
  std::string asymptote = "D";
  std::string json_path;
  std::string poles_path;  ///< --poles: residues of these poles only, no relocation
};

fit::Asymptote parseAsymptote(const std::string& text) {
  if (text == "none") return fit::Asymptote::kNone;
  if (text == "D") return fit::Asymptote::kD;
  return fit::Asymptote::kDE;  // CLI11 checked the set
}

bool finite(const fit::RationalModel& m) {
  if (!m.poles.allFinite() || !m.D.allFinite() || !m.E.allFinite()) return false;
  for (const MatrixXcd& c : m.residues) {
    if (!c.allFinite()) return false;
  }
  return true;
}

void printPoles(const fit::RationalModel& model) {
  report::Table table({"pole", "real (rad/s)", "imag (rad/s)", "frequency (Hz)", "damping ratio"},
                      {report::Align::kRight, report::Align::kRight, report::Align::kRight,
                       report::Align::kRight, report::Align::kRight});
  for (Eigen::Index n = 0; n < model.order(); ++n) {
    const Complex a = model.poles[n];
    const double magnitude = std::abs(a);
    const bool real = a.imag() == 0.0;
    table.addRow({std::to_string(n + 1), report::Number{a.real(), 6}, report::Number{a.imag(), 6},
                  real ? report::Cell("(real)") : report::Number{hzFromRadPerSecond(a.imag()), 6},
                  real || !(magnitude > 0.0) ? report::Cell("-")
                                             : report::Number{-a.real() / magnitude, 6}});
  }
  std::cout << table.render();
}

cli::CommandResult runFit(const FitArgs& args) {
  cli::RunOutputs outputs;
  outputs.declare("--json", args.json_path);
  const fit::FrequencyResponse data = fit::readFrequencyResponseCsv(args.data);
  fit::VectorFitOptions vf;
  vf.asymptote = parseAsymptote(args.asymptote);
  fit::VectorFitResult result;
  std::string order_reason;
  bool target_reached = true;
  bool noise_floor = false;
  int noise_floor_order = 0;
  Status status;
  if (!args.poles_path.empty()) {
    vf.initial_poles = fit::readPolesCsv(args.poles_path);
    vf.order = static_cast<int>(vf.initial_poles.size());
    result = fit::fitResidues(data, vf);
    status = result.outcome();
  } else if (args.order > 0) {
    vf.order = args.order;
    result = fit::vectorFit(data, vf);
    status = result.outcome();
  } else {
    fit::OrderSelectionOptions selection;
    selection.target_relative_rms_error = args.tolerance;
    selection.max_order = args.max_order;
    selection.initial_order = std::min(selection.initial_order, args.max_order);
    selection.fit = vf;
    const fit::OrderSelectionResult chosen = fit::selectOrder(data, selection);
    result = chosen.fit;
    order_reason = chosen.reason;
    target_reached = chosen.target_reached;
    noise_floor = chosen.noise_floor;
    noise_floor_order = chosen.noise_floor_order;
    status = chosen.outcome();
  }
  const fit::VectorFitSummary& s = result.summary;
  std::cout << fmt::format("{}: {} samples ({} to {} Hz), {} entries, asymptote {}\n", args.data,
                           data.sampleCount(), cli::formatNumber(data.frequencyHz()[0], 6),
                           cli::formatNumber(data.frequencyHz()[data.sampleCount() - 1], 6),
                           data.entryCount(), args.asymptote);
  std::cout << s.briefReport() << "\n";
  if (!order_reason.empty()) std::cout << "order: " << order_reason << "\n";
  std::cout << "status: " << s.message << "\n";
  std::cout << fmt::format("RMS error {}, relative RMS error {}, worst relative error {}\n",
                           cli::formatNumber(s.rms_error, 3),
                           cli::formatNumber(s.relative_rms_error, 3),
                           cli::formatNumber(s.worst_relative_error, 3));
  std::cout << fmt::format(
      "iteration: {}; model {}; error of the reported model {} (least-squares solve {}), residue "
      "condition number {}\n",
      fit::toString(s.iteration), s.usable() ? "usable" : "NOT usable",
      cli::formatNumber(s.evaluated_relative_error, 3),
      cli::formatNumber(s.claimed_relative_error, 3),
      cli::formatNumber(s.residue_condition_number, 3));
  // Exit 0 for a usable model that meets what was asked (the tolerance, with --tolerance).
  const bool ok = s.usable() && target_reached;
  if (!finite(result.model)) {
    std::cout << "FIT FAILED: the model is not finite; nothing written\n";
    return cli::finished({StatusCode::kFailed, "not finite", "the fitted model is not finite"});
  }
  printPoles(result.model);
  if (!ok) {
    std::cout << (s.status == fit::VectorFitStatus::kMaxIterations    ? "NOT CONVERGED: "
                  : s.status == fit::VectorFitStatus::kIllConditioned ? "NOT USABLE: "
                                                                      : "TOLERANCE NOT MET: ")
              << s.message << "\n";
  }
  if (!args.json_path.empty()) {
    json j = report::fitJson(result.model, s);
    if (!order_reason.empty()) {
      j["order_reason"] = order_reason;
      j["target_relative_rms_error"] = args.tolerance;
      j["target_reached"] = target_reached;
      j["noise_floor"] = noise_floor;
      if (noise_floor) j["noise_floor_order"] = noise_floor_order;
    }
    outputs.stageJson(args.json_path, j);
    for (const std::string& path : outputs.commit()) std::cout << "wrote " << path << "\n";
  }
  return cli::finished(status);
}

const bool kRegistered = cli::registerCommand(
    {"fit", 50, [](CLI::App& app) -> cli::CommandRunner {
       auto args = std::make_shared<FitArgs>();
       CLI::App* cmd = app.add_subcommand(
           "fit", "rational fit (vector fitting, common poles) of a frequency response CSV");
       cmd->add_option("DATA", args->data,
                       "CSV with header frequency_hz, re_1, im_1, re_2, im_2, ...")
           ->required()
           ->check(CLI::ExistingFile);
       CLI::Option* order = cmd->add_option("--order", args->order, "fit exactly N common poles")
                                ->default_str("")  // 0: not given, the order --tolerance picks
                                ->check(CLI::Range(1, 1000));
       cmd->add_option("--tolerance", args->tolerance,
                       "smallest order with relative RMS error <= TOL (default 1e-3)")
           ->check(CLI::Range(1e-300, 0.999999))
           ->excludes(order);
       cmd->add_option("--max-order", args->max_order,
                       "largest order tried with --tolerance (default 60)")
           ->check(CLI::Range(1, 1000))
           ->excludes(order);
       cmd->add_option("--poles", args->poles_path,
                       "CSV of given poles (re, im in rad/s, conjugates included): only their "
                       "residues are fitted, no relocation")
           ->check(CLI::ExistingFile)
           ->excludes(order)
           ->excludes("--tolerance")
           ->excludes("--max-order");
       cmd->add_option("--asymptote", args->asymptote, "none, D or DE (D + sE); default D")
           ->check(CLI::IsMember({"none", "D", "DE"}));
       cmd->add_option("--json", args->json_path, "write the model and errors as JSON");
       return [args]() { return runFit(*args); };
     }});

}  // namespace
