// lvstab report — one self-contained HTML file with the verdicts, tables and plots of the
// POGO and flight analyses of a vehicle (plotly.js inlined; works offline).
//
//   lvstab report MODEL [--time T | --sweep T0:DT:T1] [--plane pitch|yaw] [--fmin HZ]
//                       [--fmax HZ] [--samples N [--seed S] [--lhs] [--dispersions FILE]
//                       [--threads K]] [--output FILE.html] [--json FILE]
//
// POGO part: --time T analyses the (scheduled) model at T, --sweep runs the POGO sweep over
// the times (pogo/sweep.h); the flight part is the flight analysis at T or the flight sweep.
// --samples N adds the dispersion of the model's `dispersions:` (or --dispersions FILE).
// The page is a view of the report's data: --json writes exactly what the page plots.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/io/atomic_file.h"
#include "lvstab/model/flight_analyses.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/pogo_sweep.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/sweep.h"
#include "lvstab/report/json.h"
#include "lvstab/uncertainty/dispersion.h"
#include "lvstab/uncertainty/parameters.h"
#include "lvstab/view/dispersion_figures.h"
#include "lvstab/view/flight_figures.h"
#include "lvstab/view/html.h"
#include "lvstab/view/pogo_figures.h"
#include "lvstab/view/pogo_sweep_figures.h"

namespace {

using namespace lvstab;

struct ReportArgs {
  std::string model;
  std::optional<double> time_s;
  std::string sweep;
  std::string plane;
  std::optional<double> fmin_hz, fmax_hz;
  std::string output;
  std::string json_path;
  std::optional<long> samples;  ///< --samples: the dispersion
  std::uint64_t seed = 1;
  bool lhs = false;
  std::string dispersions;
  int threads = 0;
};

std::string num(double v, int digits = 4) { return cli::formatNumber(v, digits); }

std::string complexText(Complex s) {
  return fmt::format("{} {} {}j", num(s.real()), s.imag() < 0.0 ? "-" : "+",
                     num(std::abs(s.imag())));
}

/// The exact method (fast where the feed system has a measured element) on the vehicle, as
/// `lvstab pogo --method exact` (pogo::analyze(vehicle, overrides): the same reduction and
/// feed-system reach); the analysis keeps the coupled problem it solved, for the figures.
pogo::VehicleAnalysis runPogo(const model::Vehicle& vehicle, const ReportArgs& args) {
  pogo::Overrides overrides;
  const bool measured = vehicle.propulsion->hasMeasuredElements();
  overrides.method = measured ? pogo::Method::kFast : pogo::Method::kExact;
  overrides.fmin_hz = args.fmin_hz;
  overrides.fmax_hz = args.fmax_hz;
  return pogo::analyze(vehicle, overrides);
}

view::Table rootTable(const pogo::PogoResult& r) {
  view::Table t{{"kind", "s (rad/s)", "f (Hz)", "damping", "growing", "residual", "dominated by"},
                {}};
  for (const pogo::Root& root : r.roots) {
    t.rows.push_back(
        {pogo::toString(root.kind), complexText(root.s), num(root.frequencyHz(), 3),
         num(root.dampingRatio()), root.stable() ? "no" : "YES",
         fmt::format("{:.1e}", root.residual),
         fmt::format("{} ({:.0f}% structure)", root.dominatedBy(), 100.0 * root.structure_share)});
  }
  return t;
}

view::Section pogoSection(const pogo::VehicleAnalysis& run) {
  const pogo::PogoResult& r = run.result;
  view::Section s;
  s.title = fmt::format("POGO: {} - {} Hz", num(r.options.band.fmin_hz, 2),
                        num(r.options.band.fmax_hz, 2));
  s.text = r.fullReport();
  s.tables.push_back(rootTable(r));
  const view::Table margins = view::pogoMarginTable(r);
  if (!margins.rows.empty()) s.tables.push_back(margins);
  if (r.status != pogo::PogoStatus::kFailed) s.figures = view::pogoFigures(*run.problem, r);
  if (std::optional<view::Figure> f = view::pogoMarginFigure(r)) s.figures.push_back(std::move(*f));
  return s;
}

/// The POGO sweep: the (scheduled) vehicle at each time, the exact method.
view::Section pogoSweepSection(const model::ScheduledVehicle& scheduled,
                               const std::vector<double>& times, const ReportArgs& args,
                               Status& status) {
  pogo::Overrides overrides;
  overrides.fmin_hz = args.fmin_hz;
  overrides.fmax_hz = args.fmax_hz;
  const pogo::VehicleSweep sweep = pogo::analyzeSweep(scheduled, times, overrides);
  const pogo::SweepResult& r = sweep.result;
  const pogo::PogoOptions& options = sweep.options;
  status = status.worse(pogo::toStatus(
      r.status, r.status_time_s ? fmt::format("first at t = {} s", *r.status_time_s) : ""));
  view::Section s;
  s.title = fmt::format("POGO sweep: {} - {} Hz, {} times from {} to {} s",
                        num(options.band.fmin_hz, 2), num(options.band.fmax_hz, 2), times.size(),
                        num(times.front(), 2), num(times.back(), 2));
  s.text = view::pogoSweepText(r);
  s.tables = view::pogoSweepTables(r);
  s.figures = view::pogoSweepFigures(r);
  return s;
}

/// The dispersion of the model file's POGO analysis (as `lvstab dispersion` runs it).
view::Section dispersionSection(const ReportArgs& args, Status& status) {
  namespace u = uncertainty;
  const u::ModelDocument doc = u::ModelDocument::load(args.model);
  const u::DispersionSpec spec = u::dispersionSpecOf(doc, args.model, args.dispersions);
  u::DispersionOptions options;
  options.samples = *args.samples;
  options.seed = args.seed;
  options.latin_hypercube = args.lhs;
  options.threads = args.threads;
  options.margins = pogo::MarginScope::kBand;  // the report's N is small: always the margins
  const u::DispersionRun run = u::runDispersion(doc, spec, options);
  const std::vector<u::SampleResult>& samples = run.samples;
  const std::vector<pogo::Root>& nominal = run.nominal.band_roots;
  const view::DispersionCounts counts = view::countSamples(samples);
  if (counts.failed > 0) {
    status = status.worse({StatusCode::kWarning, "failed samples",
                           fmt::format("{} of {} dispersion samples could not be analysed",
                                       counts.failed, counts.samples)});
  }
  return view::dispersionSection(nominal, samples, options);
}

const flight::PlaneModel& choosePlane(const flight::FlightModel& model, const std::string& name) {
  if (name.empty()) return model.planes.front();
  const flight::PlaneModel* p =
      model.find(name == "yaw" ? flight::Plane::kYaw : flight::Plane::kPitch);
  if (p == nullptr)
    throw InputError(fmt::format("--plane {}: the model has no {} plane", name, name));
  return *p;
}

view::Table crossingTable(const flight::LoopAnalysis& a) {
  view::Table t{
      {"kind", "mode", "crossing", "omega (rad/s)", "gain margin (dB)", "phase margin (deg)"}, {}};
  for (const flight::Crossing& c : a.crossings) {
    t.rows.push_back({flight::marginKindName(c.kind), c.mode, c.gain_crossing ? "gain" : "phase",
                      num(c.omega_rad_s), c.gain_crossing ? "" : num(c.gain_db, 2),
                      c.gain_crossing ? num(c.phase_deg, 2) : ""});
  }
  return t;
}

view::Section flightSection(const flight::PlaneModel& plane, double time_s) {
  const model::PlaneAtTime at =
      model::flightAtTime(plane, time_s, flight::AnalysisOptions{}, flight::ResponseOptions{});
  const flight::LoopAnalysis& a = at.analysis;
  std::vector<flight::TimeResponse> responses;
  for (const model::FlightResponse& r : at.responses) {
    if (r.response) responses.push_back(*r.response);
  }
  view::Section s;
  s.title =
      fmt::format("Flight: {} plane at t = {} s", flight::planeName(plane.plane), num(time_s, 2));
  s.text = a.fullReport();
  s.tables.push_back(crossingTable(a));
  s.figures = view::flightFigures(a, responses);
  return s;
}

view::Section flightSweepSection(const flight::PlaneModel& plane,
                                 const std::vector<double>& times) {
  const std::vector<flight::LoopAnalysis> sweep = model::flightSweep(plane, times);
  view::Table t{{"t (s)", "closed loop", "rigid GM (dB)", "rigid PM (deg)", "aero GM (dB)",
                 "delay margin (s)"},
                {}};
  const auto opt = [](const std::optional<double>& v, int d) { return v ? num(*v, d) : "-"; };
  for (std::size_t i = 0; i < sweep.size(); ++i) {
    const flight::LoopAnalysis& a = sweep[i];
    t.rows.push_back({num(times[i], 2), a.closed_loop_stable ? "stable" : "UNSTABLE",
                      opt(a.rigid_gain_margin_db, 2), opt(a.rigid_phase_margin_deg, 2),
                      opt(a.aero_gain_margin_db, 2), opt(a.delay_margin_s, 4)});
  }
  view::Section s;
  s.title =
      fmt::format("Flight: {} plane, sweep {} - {} s ({} times)", flight::planeName(plane.plane),
                  num(times.front(), 2), num(times.back(), 2), times.size());
  s.tables.push_back(std::move(t));
  s.figures = view::flightSweepFigures(sweep);
  return s;
}

/// The coupled form (flight.coupled: true) at one time: one section per loop (pitch, yaw,
/// roll) broken with the others closed; no time responses (the plane form's).
std::vector<view::Section> coupledSections(const flight::FlightModel& model, double time_s) {
  const model::CoupledAtTime at = model::coupledFlightAtTime(model, time_s);
  const flight::CoupledAnalysis& c = at.analysis;
  std::vector<view::Section> out;
  for (const flight::CoupledLoop& l : c.loops) {
    view::Section s;
    s.title = fmt::format("Flight (coupled form): {} loop, the others closed, at t = {} s",
                          flight::channelName(l.channel), num(time_s, 2));
    s.text = out.empty() ? c.fullReport() : "";
    s.tables.push_back(crossingTable(l.analysis));
    s.figures = view::flightFigures(l.analysis, {});
    out.push_back(std::move(s));
  }
  return out;
}

/// The coupled form over flight time: one sweep section per loop.
std::vector<view::Section> coupledSweepSections(const flight::FlightModel& model,
                                                const std::vector<double>& times) {
  std::vector<std::vector<flight::LoopAnalysis>> loops(3);
  for (const model::CoupledAtTime& at : model::coupledFlightSweep(model, times)) {
    const flight::CoupledAnalysis& c = at.analysis;
    for (std::size_t k = 0; k < c.loops.size(); ++k) loops[k].push_back(c.loops[k].analysis);
  }
  std::vector<view::Section> out;
  for (flight::Channel ch :
       {flight::Channel::kPitch, flight::Channel::kYaw, flight::Channel::kRoll}) {
    view::Section s;
    s.title = fmt::format("Flight (coupled form): {} loop, sweep {} - {} s ({} times)",
                          flight::channelName(ch), num(times.front(), 2), num(times.back(), 2),
                          times.size());
    s.figures = view::flightSweepFigures(loops[static_cast<std::size_t>(ch)]);
    out.push_back(std::move(s));
  }
  return out;
}

std::string defaultOutput(const std::string& model) {
  return std::filesystem::path(model).stem().string() + "-report.html";
}

/// The vehicle at the report's time: the file as it is, or the scheduled model at --time T
/// (or the sweep's first time).
model::Vehicle vehicleAt(const model::ScheduledVehicle& scheduled, const ReportArgs& args,
                         const std::vector<double>& times) {
  if (!scheduled.isScheduled()) return model::loadVehicle(args.model);
  if (args.time_s) return scheduled.at(*args.time_s);
  if (!times.empty()) return scheduled.at(times.front());
  const std::pair<double, double> range = scheduled.timeRange();
  throw InputError(
      fmt::format("{}: the model is scheduled over [{}, {}] s: give --time T or --sweep T0:DT:T1",
                  args.model, range.first, range.second));
}

cli::CommandResult runReport(const ReportArgs& args) {
  const model::ScheduledVehicle scheduled = model::ScheduledVehicle::load(args.model);
  const std::vector<double> times =
      args.sweep.empty() ? std::vector<double>{} : cli::parseTimeSweep(args.sweep);
  const model::Vehicle vehicle = vehicleAt(scheduled, args, times);
  const bool has_pogo = vehicle.structure && vehicle.propulsion;
  if (args.samples && !has_pogo) {
    throw InputError(fmt::format(
        "{}: --samples: the dispersion needs a POGO model (structure and propulsion)", args.model));
  }
  if (!has_pogo && !vehicle.flight) {
    throw InputError(fmt::format(
        "{}: a report needs a POGO model (structure and propulsion) or a flight section",
        args.model));
  }
  view::Report report;
  report.model_path = args.model;
  report.title = fmt::format("lvstab report: {}", vehicle.name.empty() ? args.model : vehicle.name);
  Status status;
  if (has_pogo && times.empty()) {
    const pogo::VehicleAnalysis run = runPogo(vehicle, args);
    status = status.worse(run.result.outcome());
    report.sections.push_back(pogoSection(run));
  } else if (has_pogo) {
    report.sections.push_back(pogoSweepSection(scheduled, times, args, status));
  }
  if (args.samples) report.sections.push_back(dispersionSection(args, status));
  if (vehicle.flight && vehicle.flight->coupled) {
    if (!args.plane.empty()) {
      throw InputError(
          fmt::format("{}: --plane {}: the model has `flight.coupled: true` (the "
                      "report covers the pitch, yaw and roll loops together)",
                      args.model, args.plane));
    }
    const std::optional<std::pair<double, double>> range =
        flight::coupledTimeRange(*vehicle.flight);
    if (args.sweep.empty() && !args.time_s && range) {
      throw InputError(fmt::format(
          "{}: the flight section has tables over [{}, {}] s: give --time T or --sweep T0:DT:T1",
          args.model, range->first, range->second));
    }
    const std::vector<view::Section> sections =
        args.sweep.empty() ? coupledSections(*vehicle.flight, args.time_s.value_or(0.0))
                           : coupledSweepSections(*vehicle.flight, cli::parseTimeSweep(args.sweep));
    for (const view::Section& sec : sections) report.sections.push_back(sec);
  } else if (vehicle.flight) {
    const flight::PlaneModel& plane = choosePlane(*vehicle.flight, args.plane);
    if (!times.empty()) {
      report.sections.push_back(flightSweepSection(plane, times));
    } else {
      const std::optional<std::pair<double, double>> range = plane.timeRange();
      if (!args.time_s && range) {
        throw InputError(fmt::format(
            "{}: the flight section has tables over [{}, {}] s: give --time T or --sweep "
            "T0:DT:T1",
            args.model, range->first, range->second));
      }
      report.sections.push_back(flightSection(plane, args.time_s.value_or(0.0)));
    }
  }
  const std::string output = args.output.empty() ? defaultOutput(args.model) : args.output;
  if (!args.json_path.empty()) report::writeJsonFile(args.json_path, report.toJson());
  io::writeFileAtomically(output, view::renderHtml(report));
  std::cout << fmt::format("wrote {} ({} figures, {} section(s))\n", output, report.figureCount(),
                           report.sections.size());
  return cli::finished(status);
}

const bool kRegistered = cli::registerCommand(
    {"report", 70, [](CLI::App& app) -> cli::CommandRunner {
       auto args = std::make_shared<ReportArgs>();
       CLI::App* cmd = app.add_subcommand(
           "report", "self-contained HTML report with the verdicts, tables and plots");
       cli::addModelArgument(*cmd, args->model);
       CLI::Option* time =
           cmd->add_option("--time", args->time_s, "flight time of the flight analysis, s");
       cmd->add_option("--sweep", args->sweep,
                       "sweep T0:DT:T1, s: the POGO sweep and the flight sweep")
           ->excludes(time);
       cmd->add_option("--plane", args->plane, "pitch (default: the first plane) | yaw")
           ->check(CLI::IsMember({"pitch", "yaw"}));
       cmd->add_option("--fmin", args->fmin_hz, "lower end of the POGO band, Hz (default 1)");
       cmd->add_option("--fmax", args->fmax_hz, "upper end of the POGO band, Hz (default 60)");
       cmd->add_option("--output", args->output,
                       "HTML file to write (default: MODEL's stem + -report.html, here)");
       cmd->add_option("--json", args->json_path, "also write the report's data (what it plots)");
       CLI::Option* samples =
           cmd->add_option("--samples", args->samples,
                           "add the dispersion of the model's dispersions: with N samples")
               ->check(CLI::PositiveNumber);
       cmd->add_option("--seed", args->seed, "seed of the dispersion's random streams")
           ->needs(samples);
       cmd->add_flag("--lhs", args->lhs, "dispersion: Latin hypercube instead of Monte Carlo")
           ->needs(samples);
       cmd->add_option("--dispersions", args->dispersions,
                       "file with the dispersions: section (default: the model's)")
           ->check(CLI::ExistingFile)
           ->needs(samples);
       cmd->add_option("--threads", args->threads, "dispersion threads (0: all cores)")
           ->needs(samples);
       return [args]() { return runReport(*args); };
     }});

}  // namespace
