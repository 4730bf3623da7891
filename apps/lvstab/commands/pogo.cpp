// lvstab pogo — POGO (longitudinal structure–propulsion) stability of a vehicle model.
//
//   lvstab pogo MODEL [--method direct|fast|exact|all] [--fmin HZ] [--fmax HZ] [--json FILE]
//                     [--fit-order N] [--fit-tolerance TOL] [--margins none|band|all]
//   lvstab pogo MODEL --sweep T0:DT:T1 [--json FILE] [--csv FILE]   (pogo/sweep.h)
//
// Settings may also come from the model's `pogo:` section (lvstab/pogo/vehicle.h); the
// command line wins.
#include <algorithm>
#include <array>
#include <chrono>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/pogo_sweep.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/sweep.h"
#include "lvstab/propulsion/lumping.h"
#include "lvstab/report/json.h"
#include "lvstab/report/pogo_json.h"
#include "lvstab/report/table.h"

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
  bool fail_on_unstable = false;
  std::string sweep;             ///< --sweep T0:DT:T1
  std::string csv_path;          ///< --csv (with --sweep)
  std::optional<double> time_s;  ///< --time: the scheduled model at this flight time
  std::string margins = "band";  ///< --margins none|band|all
};

std::string num(double v, int digits = 4) { return cli::formatNumber(v, digits); }

std::string complexText(Complex s) {
  return fmt::format("{} {} {}j", num(s.real(), 4), s.imag() < 0.0 ? "-" : "+",
                     num(std::abs(s.imag()), 4));
}

std::string sci(double v) { return fmt::format("{:.1e}", v); }

/// g* (the frequency where the root reaches the axis), phi* in degrees, c*; "-" when none.
std::array<std::string, 3> marginTexts(const std::optional<pogo::RootMargins>& m) {
  if (!m) return {"-", "-", "-"};
  const auto text = [](const pogo::Margin& x, double scale, int digits) {
    if (x.found) return num(scale * x.value, digits);
    if (!x.beyond_limit) return std::string("n/c");
    return std::string(x.parameter == pogo::MarginParameter::kPhase ? "none" : "beyond");
  };
  std::string gain = text(m->gain, 1.0, 4);
  if (m->gain.found) gain += fmt::format(" ({} Hz)", num(m->gain.neutral_frequency_hz, 3));
  return {gain, text(m->phase, 180.0 / std::numbers::pi, 2), text(m->damping, 1.0, 4)};
}

void printBandTable(const pogo::PogoResult& r) {
  report::Table t(
      {"#", "s (rad/s)", "f (Hz)", "damping", "stable", "residual",
       "continues from (coupling -> 0)", "apparent mass", "g* (at Hz)", "phi* (deg)", "c*"},
      {report::Align::kRight, report::Align::kRight, report::Align::kRight, report::Align::kRight,
       report::Align::kLeft, report::Align::kRight, report::Align::kLeft, report::Align::kLeft,
       report::Align::kRight, report::Align::kRight, report::Align::kRight});
  int index = 0;
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    const pogo::Root& root = r.roots[i];
    if (root.kind != pogo::RootKind::kBand) continue;
    const std::array<std::string, 3> margins =
        marginTexts(i < r.margins.size() ? r.margins[i] : std::nullopt);
    t.addRow({std::to_string(++index), report::ComplexNumber{root.s},
              report::Number{root.frequencyHz(), 3}, report::Number{root.dampingRatio(), 4},
              root.stable() ? "yes" : "NO", sci(root.residual),
              root.origin.empty() ? "-" : root.origin,
              fmt::format("{:.0f}% structure", 100.0 * root.structure_share), margins[0],
              margins[1], margins[2]});
  }
  std::cout << t.render();
  std::cout
      << "g*: factor on the propulsion coupling s L_sp R L_qs at which the root is "
         "neutral (< 1: growing); phi*: rotation of the coupling; c*: factor on the "
         "structural damping (pogo/margins.h); beyond: no crossing for g up to 1e4 (down to 1e-4 "
         "for a growing root), c down to 1e-4 (up to 1e4); none: no rotation in (-180, 180] deg "
         "makes the root neutral; n/c: the root was lost on the way (JSON: the reason)\n";
}

void printOtherRoots(const pogo::PogoResult& r) {
  const auto list = [&](pogo::RootKind kind, const std::string& title) {
    std::vector<std::string> items;
    for (const pogo::Root& root : r.roots)
      if (root.kind == kind) {
        items.push_back(complexText(root.s) + (root.growing() ? " (GROWING)" : ""));
      }
    if (items.empty()) return;
    std::cout << "  " << title << ":";
    for (const std::string& s : items) std::cout << "  " << s;
    std::cout << "\n";
  };
  bool any = std::any_of(r.roots.begin(), r.roots.end(),
                         [](const pogo::Root& x) { return x.kind != pogo::RootKind::kBand; });
  if (!any) return;
  std::cout << "\nOther roots (outside the band region; a growing one makes the vehicle "
               "unstable all the same):\n";
  list(pogo::RootKind::kOutsideBand, "outside the band (rad/s)");
  list(pogo::RootKind::kReal, "real (non-oscillatory feed-line / damping dynamics, rad/s)");
  list(pogo::RootKind::kRigidBody,
       fmt::format("near zero (|s| < {:.1e} rad/s = 1e-6 x 2 pi fmax: the free-free rigid-body "
                   "motion of the vehicle, s = 0; listed as 0 when the argument principle finds "
                   "every exact root near zero inside half the tolerance, else as the fast method "
                   "gives them, not refined)",
                   r.options.band.nearZeroRadius()));
}

std::string whereText(const pogo::Root& root) {
  switch (root.kind) {
    case pogo::RootKind::kBand:
      return "in the band";
    case pogo::RootKind::kOutsideBand:
      return "outside the band";
    case pogo::RootKind::kReal:
      return "real";
    default:
      return "near zero";
  }
}

// Segments per wavelength of every lumped line at fmax, and a warning when its own modes in
// the band are more than 1 % off the distributed line's.
void printLumping(const std::vector<propulsion::LumpingCheck>& checks, double fmax_hz) {
  for (const propulsion::LumpingCheck& c : checks) {
    std::cout << fmt::format(
        "lumped line {}: {} segment(s), {} per wavelength at {} Hz; its own first "
        "{} mode(s) in the band within {}% of the distributed line's\n",
        c.element, c.segments, num(c.segments_per_wavelength, 3), num(fmax_hz, 2), c.modes_in_band,
        num(100.0 * c.worst_difference, 2));
    if (!c.ok()) {
      std::cout << fmt::format(
          "WARNING: lumping: {} differs from the distributed line by {}% (> {}%) in its "
          "own modes below {} Hz; roots near them may be lumping artefacts. Use segments: {} "
          "(or segments: auto) or a distributed_line\n",
          c.element, num(100.0 * c.worst_difference, 2),
          num(100.0 * propulsion::kLumpingTolerance, 2), num(fmax_hz, 2), c.required_segments);
    }
  }
}

// The verdict: STABLE only when no root found grows; otherwise every growing root, where.
std::string verdictText(const pogo::PogoResult& r, propulsion::Kinematics kinematics) {
  const pogo::Band& band = r.options.band;
  const std::string range = fmt::format("{}-{} Hz", num(band.fmin_hz, 2), num(band.fmax_hz, 2));
  const pogo::Root* least = nullptr;
  for (const pogo::Root& root : r.roots) {
    if (root.kind != pogo::RootKind::kBand) continue;
    if (!least || root.dampingRatio() < least->dampingRatio()) least = &root;
  }
  const std::string least_text =
      least ? fmt::format("least damped band root {} Hz, damping ratio {}",
                          num(least->frequencyHz(), 3), num(least->dampingRatio(), 4))
            : "no root in the band";
  const std::vector<pogo::Root> growing = r.growingRoots();
  if (growing.empty() && r.status == pogo::PogoStatus::kIncomplete) {
    return fmt::format(
        "VERDICT: POGO NOT DECIDED in {}: the analysis is incomplete ({}); no root found grows, "
        "but that proves nothing",
        range, least_text);
  }
  if (growing.empty()) {
    return fmt::format("VERDICT: POGO STABLE in {} ({}; no root found grows)", range, least_text);
  }
  std::string text = fmt::format("VERDICT: POGO UNSTABLE: {} growing root(s):", growing.size());
  bool near_zero_positive = false;
  for (const pogo::Root& root : growing) {
    text += fmt::format(" {} ({} Hz, damping ratio {}, {});", complexText(root.s),
                        num(root.frequencyHz(), 3), num(root.dampingRatio(), 4), whereText(root));
    if (root.kind == pogo::RootKind::kReal && std::abs(root.s) < 2.0 * kTwoPi * band.rigid_body_hz)
      near_zero_positive = true;
  }
  text += fmt::format(" the band {} alone is {} ({})", range, r.band_stable ? "stable" : "UNSTABLE",
                      least_text);
  if (near_zero_positive) {
    text += kinematics == propulsion::Kinematics::kRelative
                ? "\nnote: a positive root near zero beyond the tolerance: under kinematics: "
                  "relative this is a sign that the model breaks Galilean invariance (R(s) [1; 1] "
                  "must be O(s): check the feed elements' nodes)"
                : "\nnote: a positive root near zero: the seed's fixed-duct equations "
                  "(kinematics: seed) break Galilean invariance; kinematics: relative removes it";
  }
  return text;
}

void printComparison(const pogo::PogoResult& r) {
  std::cout << "\nComparison (seed Table 1), sorted by |Im s|, rad/s:\n";
  report::Table t(
      {"#", "direct", "fast", "exact", "|fast-direct|/|direct|", "|fast-exact|/|exact|"},
      {report::Align::kRight, report::Align::kRight, report::Align::kRight, report::Align::kRight,
       report::Align::kRight, report::Align::kRight});
  int index = 0;
  for (const pogo::Comparison& c : r.comparison) {
    t.addRow({std::to_string(++index),
              c.direct ? report::Cell(report::ComplexNumber{*c.direct}) : report::Cell("missed"),
              report::ComplexNumber{c.fast}, report::ComplexNumber{c.exact},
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

/// Highest band edge accepted on the command line (Hz), as in the `pogo:` section's table.
constexpr double kMaxBandHz = 1e6;
/// Largest |--time| accepted (s), as the tables' `time[]` ranges.
constexpr double kMaxFlightTimeS = 1e6;

/// The verdict of the command line: unstable when any root found grows (anywhere).
cli::CommandResult pogoOutcome(const pogo::PogoResult& r, bool gate) {
  std::string reason;
  for (const pogo::Root& root : r.growingRoots()) {
    reason += fmt::format("{}{} Hz grows (damping ratio {})", reason.empty() ? "" : "; ",
                          num(root.frequencyHz(), 3), num(root.dampingRatio(), 4));
  }
  cli::CommandResult result =
      cli::finished(r.outcome(), r.stable ? cli::Verdict::kStable : cli::Verdict::kUnstable,
                    reason.empty() ? "" : "POGO UNSTABLE: " + reason);
  result.gate_on_verdict = gate;
  return result;
}

/// The verdict of a sweep: the worst status over the times, unstable when a root grows at
/// any time.
cli::CommandResult sweepOutcome(const pogo::SweepResult& r, bool gate) {
  const Status status = pogo::toStatus(
      r.status, r.status_time_s ? fmt::format("first at t = {} s", *r.status_time_s) : "");
  cli::CommandResult result = cli::finished(
      status, r.first_growth_time_s ? cli::Verdict::kUnstable : cli::Verdict::kStable,
      r.first_growth_time_s
          ? fmt::format("POGO UNSTABLE: a root first grows at t = {} s", *r.first_growth_time_s)
          : "");
  result.gate_on_verdict = gate;
  return result;
}

void printSweep(const pogo::SweepResult& r) {
  std::cout << "\nTracked modes (by continuation in time, null vectors of T checked):\n";
  report::Table t({"mode", "continues from (coupling -> 0)", "times", "f (Hz) first-last",
                   "min damping", "at (s)", "first growth (s)", "least g*", "min MAC"},
                  {report::Align::kRight, report::Align::kLeft, report::Align::kRight,
                   report::Align::kRight, report::Align::kRight, report::Align::kRight,
                   report::Align::kRight, report::Align::kRight, report::Align::kRight});
  for (const pogo::TrackedMode& m : r.modes) {
    double least_gain = std::numeric_limits<double>::infinity();
    bool in_band = false;
    for (const pogo::TrackPoint& p : m.points) {
      in_band = in_band || p.root.kind == pogo::RootKind::kBand;
      if (p.margins && p.margins->gain.found)
        least_gain = std::min(least_gain, p.margins->gain.value);
    }
    if (!in_band) continue;
    t.addRow({std::to_string(m.id), m.named() ? m.name : "-", std::to_string(m.points.size()),
              fmt::format("{}-{}", num(m.points.front().root.frequencyHz(), 3),
                          num(m.points.back().root.frequencyHz(), 3)),
              num(m.min_damping_ratio, 4), num(m.min_damping_time_s, 2),
              m.first_growth_time_s ? num(*m.first_growth_time_s, 2) : "-",
              std::isfinite(least_gain) ? num(least_gain, 4) : "-", num(m.min_mac, 3)});
  }
  std::cout << t.render();
  for (const pogo::Coalescence& c : r.coalescences) {
    std::cout << fmt::format(
        "coalescence: mode {} (feed) within {}% of mode {} (structure), uncoupled frequencies, "
        "from {} s to {} s, closest at {} s ({}%, {} Hz; the coupled roots {}% apart there)\n",
        c.feed_mode, num(100.0 * pogo::SweepOptions{}.coalescence_share, 1), c.structure_mode,
        num(c.start_time_s, 2), num(c.end_time_s, 2), num(c.closest_time_s, 2),
        num(100.0 * c.closest_share, 2), num(c.frequency_hz, 3), num(100.0 * c.coupled_share, 2));
  }
  if (r.coalescences.empty())
    std::cout << "no coalescence (no feed mode within 5% of a structure mode, uncoupled)\n";
  std::cout << fmt::format("fit: {} pole relocations per time on average (warm-started)\n",
                           num(r.meanFitIterations(), 2));
  if (r.continued_steps > 0) {
    std::cout << fmt::format(
        "continued: {} of {} times from the time before (R(s) does not change: no fast method "
        "there, the count decides; {} analysed afresh)\n",
        r.continued_steps, r.steps.size(), r.continuation_fallbacks);
  }
  if (r.status != pogo::PogoStatus::kOk) {
    std::cout << fmt::format("note: status {} first at {} s\n", pogo::toString(r.status),
                             num(*r.status_time_s, 2));
  }
  std::cout << (r.first_growth_time_s
                    ? fmt::format("VERDICT: POGO UNSTABLE: a root first grows at {} s\n",
                                  num(*r.first_growth_time_s, 2))
                    : std::string("VERDICT: POGO STABLE at every time (no root found grows)\n"));
}

cli::CommandResult runSweep(const PogoArgs& args) {
  cli::RunOutputs outputs;
  outputs.declare("--json", args.json_path);
  outputs.declare("--csv", args.csv_path);
  const std::vector<double> times = cli::parseTimeSweep(args.sweep);
  const model::ScheduledVehicle vehicle = model::ScheduledVehicle::load(args.model);
  pogo::Overrides overrides;
  if (!args.method.empty()) overrides.method = pogo::methodFromString(args.method);
  if (overrides.method && *overrides.method != pogo::Method::kExact)
    throw InputError("--sweep: the sweep runs the exact method; --method must be exact");
  overrides.fmin_hz = args.fmin_hz;
  overrides.fmax_hz = args.fmax_hz;
  overrides.fit_order = args.fit_order;
  overrides.fit_tolerance = args.fit_tolerance;
  overrides.margins = pogo::marginScopeFromString(args.margins);
  pogo::SweepProgress progress;
  if (isatty(STDERR_FILENO) != 0) {
    progress = [](int done, int total, double t) {
      std::cerr << fmt::format("\rpogo sweep: {}/{} times (t = {} s)", done, total, t)
                << (done == total ? "\n" : "") << std::flush;
    };
  }
  const pogo::VehicleSweep sweep = pogo::analyzeSweep(vehicle, times, overrides, progress);
  const pogo::SweepResult& r = sweep.result;
  const std::string name = sweep.name.empty() ? args.model : sweep.name;
  std::cout << fmt::format(
      "POGO sweep of {}: exact method, band {}-{} Hz, {} times from {} to {} s\n", name,
      num(sweep.options.band.fmin_hz, 2), num(sweep.options.band.fmax_hz, 2), times.size(),
      num(times.front(), 2), num(times.back(), 2));
  printSweep(r);
  std::cout << fmt::format("time: {:.1f} ms\n", 1e3 * r.seconds);
  if (!args.json_path.empty()) outputs.stageJson(args.json_path, report::sweepJson(r));
  if (!args.csv_path.empty()) outputs.stage(args.csv_path, report::sweepCsv(r));
  outputs.commit();
  return sweepOutcome(r, args.fail_on_unstable);
}

cli::CommandResult runPogo(const PogoArgs& args) {
  if (!args.sweep.empty()) return runSweep(args);
  if (!args.csv_path.empty()) throw InputError("--csv: only with --sweep");
  const auto t0 = std::chrono::steady_clock::now();
  cli::RunOutputs outputs;
  outputs.declare("--json", args.json_path);
  const model::Vehicle vehicle = args.time_s
                                     ? model::ScheduledVehicle::load(args.model).at(*args.time_s)
                                     : model::loadVehicle(args.model);
  pogo::Overrides overrides;
  if (!args.method.empty()) overrides.method = pogo::methodFromString(args.method);
  overrides.fmin_hz = args.fmin_hz;
  overrides.fmax_hz = args.fmax_hz;
  overrides.fit_order = args.fit_order;
  overrides.fit_tolerance = args.fit_tolerance;
  overrides.margins = pogo::marginScopeFromString(args.margins);
  const pogo::VehicleAnalysis analysis = pogo::analyze(vehicle, overrides);
  const pogo::PogoResult& r = analysis.result;
  const pogo::PogoOptions& options = r.options;
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const std::string name = vehicle.name.empty() ? args.model : vehicle.name;
  std::cout << fmt::format("POGO stability of {}: method {}, band {}-{} Hz, {} structural DOFs{}\n",
                           name, pogo::toString(options.method), num(options.band.fmin_hz, 2),
                           num(options.band.fmax_hz, 2), analysis.coupled_dofs,
                           vehicle.propulsion->isTranscendental() ? ", transcendental R(s)" : "");
  if (analysis.reduced) {
    const pogo::ReductionReport& red = analysis.reduction;
    std::cout << fmt::format(
        "(Craig-Bampton reduction of {} to {} DOFs, cut-off {} Hz{}; {})\n", red.full_dofs,
        analysis.coupled_dofs, num(red.cutoff_hz, 1),
        red.automatic ? fmt::format(", automatic: {:g} x fmax", pogo::kAutoCutoffOverFmax) : "",
        red.estimated()
            ? fmt::format("reduction effect on the band roots at most {:.1e} (relative; twice "
                          "the change with {} modes, cut-off {} Hz)",
                          red.effect, red.check_interior_modes, num(red.check_cutoff_hz, 1))
            : std::string("reduction effect not estimated"));
  }
  for (const std::string& w : r.warnings) std::cerr << "warning: pogo: " << w << "\n";
  if (r.status == pogo::PogoStatus::kFailed) {
    std::cout << "analysis failed: " << r.message << "\n";
    return pogoOutcome(r, args.fail_on_unstable);
  }
  std::cout << "\nRoots of det T(s) in the band (s = sigma + j omega):\n";
  printBandTable(r);
  printOtherRoots(r);
  if (options.method == pogo::Method::kAll) printComparison(r);
  std::cout << "\n";
  if (r.fast && r.fast->from_state_space) {
    std::cout << fmt::format(
        "fast method: R(s) from the network's state space ({} poles, no fit; within {:.1e} of "
        "R(s) at {} checks; built in {:.1f} ms, before the timed analysis), {} coupled DOFs\n",
        r.fast->fit_order, r.fast->fit_error, r.fast->fit_samples, 1e3 * r.fast->fit_seconds,
        r.fast->augmented_dofs);
  } else if (r.fast) {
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
  printLumping(analysis.lumping, options.band.fmax_hz);
  std::string verdict = verdictText(r, vehicle.propulsion->description().kinematics);
  if (r.status != pogo::PogoStatus::kOk)
    verdict += fmt::format(" [status: {}]", pogo::toString(r.status));
  std::cout << verdict << "\n";
  std::cout << fmt::format("time: {:.1f} ms total", 1e3 * total);
  if (r.fast) std::cout << fmt::format(", fast {:.2f} ms", 1e3 * r.fast_seconds);
  if (r.exact) std::cout << fmt::format(", exact {:.2f} ms", 1e3 * r.exact_seconds);
  if (r.direct) std::cout << fmt::format(", direct {:.2f} ms", 1e3 * r.direct_seconds);
  std::cout << "\n";
  if (!args.json_path.empty()) {
    json j = report::vehicleAnalysisJson(analysis);
    j["timing_s"]["total"] = total;
    outputs.stageJson(args.json_path, j);
  }
  outputs.commit();
  return pogoOutcome(r, args.fail_on_unstable);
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
       cli::addFailOnUnstable(*cmd, args->fail_on_unstable);
       cmd->add_option("--sweep", args->sweep,
                       "T0:DT:T1 (s): the exact method at every time, modes tracked");
       cmd->add_option("--csv", args->csv_path, "with --sweep: one row per time and tracked mode");
       cmd->add_option("--margins", args->margins,
                       "roots that get gain, phase and damping margins: none, band (the band "
                       "roots and every growing root) or all (every oscillatory root)")
           ->check(CLI::IsMember({"none", "band", "all"}));
       cmd->add_option("--time", args->time_s,
                       "flight time, s: the model's tables over time evaluated there")
           ->check(cli::finiteRange(-kMaxFlightTimeS, kMaxFlightTimeS));
       return [args]() { return runPogo(*args); };
     }});

}  // namespace
