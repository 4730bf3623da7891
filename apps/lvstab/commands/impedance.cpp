// lvstab impedance MODEL --fmin HZ --fmax HZ --points N [--log] [--csv FILE] [--json FILE]
//
// The propulsion velocity impedance R(j omega) (seed eq. 8) on a frequency grid, and the
// propulsion-only modes (structure held fixed).
//
// JSON: {"frequency_hz": [f_0, ...], "R": [R_0, ...]} with R[k][i][j] = [re, im] of entry
// (i, j) of R at frequency_hz[k] (i = force row F1..F4, j = velocity column xdot_T,
// xdot_pump); plus "rows", "columns", "units" describing them.
// CSV: `frequency [Hz]`, then for each entry R<i><j> (1-based) the columns
// `R<i><j>_abs [N s/m]`, `R<i><j>_phase [deg]`.
#include <cmath>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "lvstab/io/atomic_file.h"
#include "lvstab/io/csv.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/propulsion/state_space.h"
#include "lvstab/report/json.h"
#include "lvstab/report/table.h"

namespace {

using lvstab::Complex;
using lvstab::InputError;
using lvstab::Matrix42cd;

struct ImpedanceArgs {
  std::string model;
  double fmin_hz = 0.0;
  double fmax_hz = 0.0;
  int points = 0;
  bool log_spacing = false;
  std::string csv;
  std::string json;
};

const char* const kRowNames[4] = {"F1 tank momentum (tank node)",
                                  "F2 tank outlet pressure (tank node)", "F3 pump (pump node)",
                                  "F4 thrust (chamber node)"};
const char* const kColumnNames[2] = {"xdot_T (tank node velocity)",
                                     "xdot_pump (pump node velocity)"};

void validate(const ImpedanceArgs& a) {
  if (!std::isfinite(a.fmin_hz) || a.fmin_hz < 0.0) {
    throw InputError(fmt::format("--fmin: expected a frequency >= 0 Hz, found {}", a.fmin_hz));
  }
  if (!std::isfinite(a.fmax_hz) || !(a.fmax_hz > a.fmin_hz)) {
    throw InputError(fmt::format("--fmax: expected a frequency above --fmin ({} Hz), found {}",
                                 a.fmin_hz, a.fmax_hz));
  }
  if (a.points < 2) {
    throw InputError(fmt::format("--points: expected an integer >= 2, found {}", a.points));
  }
  if (a.log_spacing && !(a.fmin_hz > 0.0)) {
    throw InputError(
        fmt::format("--log: needs --fmin > 0 for a logarithmic grid, found --fmin {}", a.fmin_hz));
  }
}

std::vector<double> grid(const ImpedanceArgs& a) {
  std::vector<double> f(static_cast<std::size_t>(a.points));
  for (int k = 0; k < a.points; ++k) {
    const double t = static_cast<double>(k) / (a.points - 1);
    f[static_cast<std::size_t>(k)] = a.log_spacing ? a.fmin_hz * std::pow(a.fmax_hz / a.fmin_hz, t)
                                                   : a.fmin_hz + (a.fmax_hz - a.fmin_hz) * t;
  }
  f.back() = a.fmax_hz;
  return f;
}

double phaseDeg(Complex z) { return std::arg(z) * 180.0 / std::numbers::pi; }

std::string csvText(const std::vector<double>& f, const std::vector<Matrix42cd>& r) {
  std::vector<lvstab::io::CsvColumn> columns = {{"frequency", "Hz"}};
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      columns.push_back({fmt::format("R{}{}_abs", i + 1, j + 1), "N s/m"});
      columns.push_back({fmt::format("R{}{}_phase", i + 1, j + 1), "deg"});
    }
  }
  lvstab::io::CsvWriter csv(std::move(columns));
  for (std::size_t k = 0; k < f.size(); ++k) {
    csv.number(f[k]);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 2; ++j) csv.number(std::abs(r[k](i, j))).number(phaseDeg(r[k](i, j)));
    }
    csv.endRow();
  }
  return csv.str();
}

nlohmann::json jsonDocument(const std::vector<double>& f, const std::vector<Matrix42cd>& r) {
  nlohmann::json values = nlohmann::json::array();
  for (const Matrix42cd& m : r) {
    nlohmann::json rows = nlohmann::json::array();
    for (int i = 0; i < 4; ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (int j = 0; j < 2; ++j) row.push_back(lvstab::report::complexToJson(m(i, j)));
      rows.push_back(row);
    }
    values.push_back(rows);
  }
  nlohmann::json doc;
  doc["frequency_hz"] = f;
  doc["R"] = values;
  doc["layout"] = "R[k][i][j] = [re, im] at frequency_hz[k]; i: force row, j: velocity column";
  doc["rows"] = std::vector<std::string>(std::begin(kRowNames), std::end(kRowNames));
  doc["columns"] = std::vector<std::string>(std::begin(kColumnNames), std::end(kColumnNames));
  doc["units"] = "N s/m (force per velocity); R = F / xdot";
  return doc;
}

lvstab::cli::CommandResult run(const ImpedanceArgs& args) {
  lvstab::cli::RunOutputs outputs;
  outputs.declare("--csv", args.csv);
  outputs.declare("--json", args.json);
  validate(args);
  const lvstab::model::Vehicle vehicle = lvstab::model::loadVehicle(args.model);
  if (!vehicle.propulsion) {
    throw InputError(args.model + ": no 'propulsion' section: nothing to compute");
  }
  const std::optional<lvstab::propulsion::FeedSystem>& feed = vehicle.propulsion;

  const std::vector<double> f = grid(args);
  std::vector<Matrix42cd> r;
  r.reserve(f.size());
  for (const double fk : f) {
    const Matrix42cd rk = feed->velocityImpedance(Complex(0.0, lvstab::radPerSecondFromHz(fk)));
    if (!rk.allFinite()) {
      throw InputError(fmt::format(
          "R(j omega) is not finite at {} Hz (a pole of R on the imaginary axis: an undamped "
          "propulsion mode); move the grid or add damping",
          fk));
    }
    r.push_back(rk);
  }
  if (!args.csv.empty()) outputs.stage(args.csv, csvText(f, r));
  if (!args.json.empty()) outputs.stageJson(args.json, jsonDocument(f, r));
  outputs.commit();

  if (args.csv.empty() && args.json.empty()) {
    std::cout << fmt::format(
        "propulsion velocity impedance R(j omega), F = R [xdot_T; xdot_pump] (seed eq. 8)\n"
        "  tank node '{}', pump node '{}', chamber node '{}', {} engine(s)\n"
        "  |R| in N s/m, arg (phase) in degrees\n\n",
        feed->tankNode(), feed->pumpNode(), feed->chamberNode(), feed->engines());
    std::vector<std::string> headers = {"f (Hz)"};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 2; ++j) {
        headers.push_back(fmt::format("|R{}{}|", i + 1, j + 1));
        headers.push_back(fmt::format("arg{}{}", i + 1, j + 1));
      }
    }
    lvstab::report::Table table(
        headers, std::vector<lvstab::report::Align>(headers.size(), lvstab::report::Align::kRight));
    const std::size_t shown = std::min<std::size_t>(f.size(), 40);
    for (std::size_t n = 0; n < shown; ++n) {
      const std::size_t k = shown == f.size() ? n : n * (f.size() - 1) / (shown - 1);
      std::vector<lvstab::report::Cell> cells = {lvstab::report::Number{f[k], 3}};
      for (int i = 0; i < 4; ++i) {
        for (int j = 0; j < 2; ++j) {
          cells.emplace_back(lvstab::report::Number{std::abs(r[k](i, j)), 3});
          cells.emplace_back(lvstab::report::Number{phaseDeg(r[k](i, j)), 1});
        }
      }
      table.addRow(std::move(cells));
    }
    std::cout << table.render();
    if (shown < f.size()) {
      std::cout << fmt::format("({} of {} frequencies shown; use --csv or --json for all)\n", shown,
                               f.size());
    }
  } else {
    std::cout << fmt::format("R(j omega) at {} frequencies, {} .. {} Hz{}{}\n", f.size(),
                             args.fmin_hz, args.fmax_hz,
                             args.csv.empty() ? "" : ", CSV: " + args.csv,
                             args.json.empty() ? "" : ", JSON: " + args.json);
  }
  const lvstab::propulsion::ModesSummary modes = lvstab::propulsion::propulsionModes(*feed);
  std::cout << "\npropulsion-only modes (structure held fixed):\n";
  if (modes.status == lvstab::propulsion::ModesStatus::kOk) {
    std::cout << modes.fullReport();
  } else {
    std::cout << "  " << modes.message << "\n";
  }
  return lvstab::cli::done();
}

const bool kRegistered = lvstab::cli::registerCommand(
    {"impedance", 30, [](CLI::App& app) -> lvstab::cli::CommandRunner {
       CLI::App* command = app.add_subcommand(
           "impedance",
           "Propulsion velocity impedance R(j omega) (4 x 2, F = R [xdot_T; xdot_pump]) on a "
           "frequency grid, and the propulsion-only modes");
       auto args = std::make_shared<ImpedanceArgs>();
       lvstab::cli::addModelArgument(*command, args->model);
       command->add_option("--fmin", args->fmin_hz, "lowest frequency, Hz")->required();
       command->add_option("--fmax", args->fmax_hz, "highest frequency, Hz")->required();
       command->add_option("--points", args->points, "number of frequencies (>= 2)")->required();
       command->add_flag("--log", args->log_spacing, "logarithmic spacing (needs --fmin > 0)");
       command->add_option("--csv", args->csv,
                           "write |R| and phase (deg) of every entry per frequency to FILE");
       command->add_option("--json", args->json,
                           "write {\"frequency_hz\": [...], \"R\": [k][i][j] = [re, im]} to FILE");
       return [args]() { return run(*args); };
     }});

}  // namespace
