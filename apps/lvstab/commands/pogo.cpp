// lvstab pogo — POGO (longitudinal structure–propulsion) stability of a vehicle model.
//
//   lvstab pogo MODEL [--method direct|fast|exact|all] [--fmin HZ] [--fmax HZ] [--json FILE]
//                     [--fit-order N] [--fit-tolerance TOL]
//
// Settings may also come from the model's `pogo:` section (lvstab/pogo/vehicle.h); the
// command line wins.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/vehicle.h"
#include "lvstab/propulsion/reader.h"
#include "lvstab/report/json.h"
#include "lvstab/report/table.h"
#include "lvstab/structure/craig_bampton.h"
#include "lvstab/structure/structure_reader.h"

namespace {

using namespace lvstab;
using nlohmann::json;

struct PogoArgs {
  std::string model;
  std::string method;
  std::optional<double> fmin_hz;
  std::optional<double> fmax_hz;
  std::optional<int> fit_order;
  std::optional<double> fit_tolerance;
  std::string json_path;
};

std::string num(double v, int digits = 4) { return cli::formatNumber(v, digits); }

std::string complexText(Complex s) {
  return fmt::format("{} {} {}j", num(s.real(), 4), s.imag() < 0.0 ? "-" : "+",
                     num(std::abs(s.imag()), 4));
}

std::string sci(double v) { return fmt::format("{:.1e}", v); }

void printBandTable(const pogo::PogoResult& r) {
  report::Table t(
      {"#", "s (rad/s)", "f (Hz)", "damping", "stable", "residual", "dominated by"},
      {report::Align::kRight, report::Align::kRight, report::Align::kRight, report::Align::kRight,
       report::Align::kLeft, report::Align::kRight, report::Align::kLeft});
  int index = 0;
  for (const pogo::Root& root : r.roots) {
    if (root.kind != pogo::RootKind::kBand) continue;
    t.addRow(
        {std::to_string(++index), complexText(root.s), num(root.frequencyHz(), 3),
         num(root.dampingRatio(), 4), root.stable() ? "yes" : "NO", sci(root.residual),
         fmt::format("{} ({:.0f}% structure)", root.dominatedBy(), 100.0 * root.structure_share)});
  }
  std::cout << t.render();
}

void printOtherRoots(const pogo::PogoResult& r) {
  const auto list = [&](pogo::RootKind kind, const char* title) {
    std::vector<std::string> items;
    for (const pogo::Root& root : r.roots)
      if (root.kind == kind) items.push_back(complexText(root.s));
    if (items.empty()) return;
    std::cout << "  " << title << ":";
    for (const std::string& s : items) std::cout << "  " << s;
    std::cout << "\n";
  };
  bool any = std::any_of(r.roots.begin(), r.roots.end(),
                         [](const pogo::Root& x) { return x.kind != pogo::RootKind::kBand; });
  if (!any) return;
  std::cout << "\nOther roots (they do not decide POGO stability in the band):\n";
  list(pogo::RootKind::kOutsideBand, "outside the band (rad/s)");
  list(pogo::RootKind::kReal, "real (non-oscillatory feed-line / damping dynamics, rad/s)");
  list(pogo::RootKind::kRigidBody,
       "near zero (|s| < 2 pi x 0.05 Hz: the free-free rigid-body motion of the vehicle; "
       "not refined, shown as the fast method gives them)");
}

void printComparison(const pogo::PogoResult& r) {
  std::cout << "\nComparison (seed Table 1), sorted by |Im s|, rad/s:\n";
  report::Table t(
      {"#", "direct", "fast", "exact", "|fast-direct|/|direct|", "|fast-exact|/|exact|"},
      {report::Align::kRight, report::Align::kRight, report::Align::kRight, report::Align::kRight,
       report::Align::kRight, report::Align::kRight});
  int index = 0;
  for (const pogo::Comparison& c : r.comparison) {
    t.addRow({std::to_string(++index), c.direct ? complexText(*c.direct) : "missed",
              complexText(c.fast), complexText(c.exact),
              c.direct ? sci(std::abs(c.fast - *c.direct) / std::abs(*c.direct)) : "-",
              sci(c.fast_vs_exact)});
  }
  std::cout << t.render();
  std::cout << fmt::format(
      "direct method: {} of {} band roots found, {} missed ({} starts, {} converged); "
      "max |fast-exact|/|exact| = {:.2e}\n",
      static_cast<int>(r.comparison.size()) - r.direct_missed, r.comparison.size(), r.direct_missed,
      r.direct->starts, r.direct->converged_starts, r.max_fast_vs_exact);
}

json rootJson(const pogo::Root& root) {
  return {{"real", root.s.real()},
          {"imag", root.s.imag()},
          {"frequency_hz", root.frequencyHz()},
          {"damping_ratio", root.dampingRatio()},
          {"stable", root.stable()},
          {"residual", root.residual},
          {"kind", pogo::toString(root.kind)},
          {"in_band", root.kind == pogo::RootKind::kBand},
          {"dominated_by", root.dominatedBy()},
          {"structure_share", root.structure_share},
          {"converged", root.converged}};
}

json resultJson(const pogo::PogoResult& r) {
  json j;
  j["method"] = pogo::toString(r.options.method);
  j["band_hz"] = {r.options.band.fmin_hz, r.options.band.fmax_hz};
  j["stable"] = r.stable;
  j["status"] = pogo::toString(r.status);
  j["message"] = r.message;
  json ev = json::array();
  for (const pogo::Root& root : r.roots) ev.push_back(rootJson(root));
  j["eigenvalues"] = ev;
  json timing = json::object();
  if (r.fast) timing["fast"] = r.fast_seconds;
  if (r.exact) timing["exact"] = r.exact_seconds;
  if (r.direct) timing["direct"] = r.direct_seconds;
  j["timing_s"] = timing;
  if (r.fast) {
    j["fit"] = {{"order", r.fast->fit_order},
                {"relative_rms_error", r.fast->fit_error},
                {"samples", r.fast->fit_samples},
                {"coupled_dofs", r.fast->augmented_dofs}};
  }
  if (r.exact) {
    const pogo::Completeness& c = r.exact->completeness;
    j["completeness"] = {{"status", pogo::toString(c.status)},
                         {"winding", c.winding},
                         {"poles_inside", c.poles_inside},
                         {"count", c.count},
                         {"found", c.found},
                         {"recovered", c.recovered},
                         {"region_re_rad_s", {c.region_re_min, c.region_re_max}},
                         {"region_im_rad_s", {c.region_im_min, c.region_im_max}}};
    j["max_band_residual"] = r.exact->max_band_residual;
  }
  if (r.fast && r.exact) j["max_fast_vs_exact"] = r.max_fast_vs_exact;
  if (!r.comparison.empty()) {
    json cmp = json::array();
    for (const pogo::Comparison& c : r.comparison) {
      json e = {{"exact", report::complexToJson(c.exact)},
                {"fast", report::complexToJson(c.fast)},
                {"fast_vs_exact", c.fast_vs_exact}};
      e["direct"] = c.direct ? report::complexToJson(*c.direct) : json(nullptr);
      cmp.push_back(e);
    }
    j["comparison"] = cmp;
    j["direct_found"] = static_cast<int>(r.comparison.size()) - r.direct_missed;
    j["direct_missed"] = r.direct_missed;
  }
  return j;
}

/// Highest band edge accepted on the command line (Hz), as in the `pogo:` section's table.
constexpr double kMaxBandHz = 1e6;

int runPogo(const PogoArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  cli::RunOutputs outputs;
  outputs.declare("--json", args.json_path);
  const std::unique_ptr<io::Document> doc = model::openVehicleFile(args.model);
  const io::NodeView top = doc->root();
  if (!top.has("structure") || !top.has("propulsion")) {
    throw InputError(fmt::format(
        "{}: a POGO analysis needs the 'structure' and 'propulsion' sections", args.model));
  }
  std::optional<structure::StructuralModel> structure_model =
      structure::readStructure(top.child("structure"));
  const std::vector<std::string>* labels =
      structure_model ? &structure_model->dofLabels() : nullptr;
  std::optional<propulsion::FeedSystem> feed =
      propulsion::readPropulsion(top.child("propulsion"), labels);
  std::optional<pogo::PogoSettings> settings = pogo::PogoSettings{};
  if (const std::optional<io::NodeView> section = top.optionalChild("pogo")) {
    settings = pogo::readPogoSettings(*section);
  }
  doc->throwIfProblems();
  pogo::PogoOptions options = settings->options;
  if (!args.method.empty()) options.method = pogo::methodFromString(args.method);
  if (args.fmin_hz) options.band.fmin_hz = *args.fmin_hz;
  if (args.fmax_hz) options.band.fmax_hz = *args.fmax_hz;
  if (args.fit_order) options.fast.fit_order = *args.fit_order;
  if (args.fit_tolerance) options.fast.fit_tolerance = *args.fit_tolerance;
  options.validate();
  if (feed->hasMeasuredElements() && options.method != pogo::Method::kFast) {
    throw InputError(fmt::format(
        "{}: the feed system has a measured element (R(s) known only on the imaginary axis); "
        "only --method fast can use it, found --method {}",
        args.model, pogo::toString(options.method)));
  }
  const structure::StructuralModel* used = &*structure_model;
  std::optional<structure::ReducedStructure> reduced;
  if (settings->reduction_cutoff_hz > 0.0) {
    std::vector<std::string> kept = {feed->tankNode()};
    for (const std::string& n : {feed->pumpNode(), feed->chamberNode()})
      if (std::find(kept.begin(), kept.end(), n) == kept.end()) kept.push_back(n);
    structure::ReductionOptions ro;
    ro.cutoff_frequency_hz = settings->reduction_cutoff_hz;
    reduced = structure::reduceCraigBampton(*structure_model, kept, ro);
    used = &reduced->model;
  }
  const pogo::CoupledProblem problem = pogo::coupledProblem(*used, *feed);
  const pogo::PogoResult r = pogo::analyze(problem, options);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string name = top.has("name") ? top.child("name").asString() : args.model;
  std::cout << fmt::format("POGO stability of {}: method {}, band {}-{} Hz, {} structural DOFs{}\n",
                           name, pogo::toString(options.method), num(options.band.fmin_hz, 2),
                           num(options.band.fmax_hz, 2), problem.size(),
                           feed->isTranscendental() ? ", transcendental R(s)" : "");
  if (reduced) {
    std::cout << fmt::format("(Craig-Bampton reduction to {} DOFs, cut-off {} Hz)\n",
                             reduced->model.size(), num(settings->reduction_cutoff_hz, 1));
  }
  if (r.status == pogo::PogoStatus::kFailed) {
    std::cout << "analysis failed: " << r.message << "\n";
    return cli::kExitNumericalFailure;
  }
  std::cout << "\nRoots of det T(s) in the band (s = sigma + j omega):\n";
  printBandTable(r);
  printOtherRoots(r);
  if (options.method == pogo::Method::kAll) printComparison(r);
  std::cout << "\n";
  if (r.fast) {
    std::cout << fmt::format(
        "fast method: rational fit of R(s)/s of order {} from {} samples (worst entry's "
        "relative RMS error {:.1e}, there and at the midpoints), {} coupled DOFs\n",
        r.fast->fit_order, r.fast->fit_samples, r.fast->fit_error, r.fast->augmented_dofs);
  }
  if (r.exact) {
    const pogo::Completeness& c = r.exact->completeness;
    std::cout << fmt::format(
        "completeness: {} - argument principle counts {} root(s) in the band region "
        "(winding {} + {} pole(s) of R(s)), {} found{}\n",
        pogo::toString(c.status), c.count, c.winding, c.poles_inside, c.found,
        c.recovered > 0 ? fmt::format(" ({} recovered by search)", c.recovered) : "");
    if (r.fast) {
      std::cout << fmt::format(
          "fast vs exact: max relative difference {:.2e} over the band roots; "
          "max residual {:.1e}\n",
          r.max_fast_vs_exact, r.exact->max_band_residual);
    }
  }
  if (!r.message.empty()) std::cout << "note: " << r.message << "\n";
  // Verdict.
  const pogo::Root* least = nullptr;
  for (const pogo::Root& root : r.roots) {
    if (root.kind != pogo::RootKind::kBand) continue;
    if (!least || root.dampingRatio() < least->dampingRatio()) least = &root;
  }
  std::string verdict =
      fmt::format("VERDICT: POGO {} in {}-{} Hz", r.stable ? "STABLE" : "UNSTABLE",
                  num(options.band.fmin_hz, 2), num(options.band.fmax_hz, 2));
  if (least) {
    verdict += fmt::format(" (least damped root {} Hz, damping ratio {})",
                           num(least->frequencyHz(), 3), num(least->dampingRatio(), 4));
  } else {
    verdict += " (no root in the band)";
  }
  if (r.status != pogo::PogoStatus::kOk)
    verdict += fmt::format(" [status: {}]", pogo::toString(r.status));
  std::cout << verdict << "\n";
  std::cout << fmt::format("time: {:.1f} ms total", 1e3 * total);
  if (r.fast) std::cout << fmt::format(", fast {:.2f} ms", 1e3 * r.fast_seconds);
  if (r.exact) std::cout << fmt::format(", exact {:.2f} ms", 1e3 * r.exact_seconds);
  if (r.direct) std::cout << fmt::format(", direct {:.2f} ms", 1e3 * r.direct_seconds);
  std::cout << "\n";
  if (!args.json_path.empty()) {
    json j = resultJson(r);
    j["timing_s"]["total"] = total;
    outputs.stageJson(args.json_path, j);
  }
  outputs.commit();
  return cli::kExitOk;
}

const bool kRegistered = cli::registerCommand(
    {"pogo", 30, [](CLI::App& app) -> cli::CommandRunner {
       auto args = std::make_shared<PogoArgs>();
       CLI::App* cmd = app.add_subcommand(
           "pogo", "POGO stability: roots of det T(s) (direct, fast, exact methods)");
       cli::addModelArgument(*cmd, args->model);
       cmd->add_option("--method", args->method, "direct | fast | exact (default) | all")
           ->check(CLI::IsMember({"direct", "fast", "exact", "all"}));
       cmd->add_option("--fmin", args->fmin_hz, "lower end of the band, Hz (default 1)")
           ->check(cli::finiteRange(0.0, kMaxBandHz, true));
       cmd->add_option("--fmax", args->fmax_hz, "upper end of the band, Hz (default 60)")
           ->check(cli::finiteRange(0.0, kMaxBandHz, true));
       cmd->add_option("--fit-order", args->fit_order, "order of the fit of R(s)/s (0: automatic)");
       cmd->add_option("--fit-tolerance", args->fit_tolerance,
                       "target relative RMS error of the fit (default 1e-8)")
           ->check(cli::finiteRange(0.0, 1.0, true));
       cmd->add_option("--json", args->json_path, "write the result as JSON");
       return [args]() { return runPogo(*args); };
     }});

}  // namespace
