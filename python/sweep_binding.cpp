// lvstab — Python bindings of the vehicle along the flight: lvstab.ScheduledVehicle (what
// lvstab.load gives for a file with tables over time) and lvstab.pogo_sweep, the POGO sweep
// of `lvstab pogo MODEL --sweep T0:DT:T1` (lvstab/pogo/sweep.h).
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "binding_common.h"
#include "lvstab/core/error.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/pogo_sweep.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/sweep.h"
#include "lvstab/report/pogo_json.h"

namespace lvstab::python {

namespace {

/// A sweep and the options it ran with (lvstab/model/pogo_sweep.h).
using PogoSweep = pogo::VehicleSweep;

/// What `lvstab pogo MODEL --sweep T0:DT:T1` computes (pogo::analyzeSweep), without the GIL.
template <typename V>
PogoSweep runSweep(const V& vehicle, double t0_s, double dt_s, double t1_s,
                   const std::optional<double>& fmin_hz, const std::optional<double>& fmax_hz,
                   const std::optional<int>& fit_order,
                   const std::optional<double>& fit_tolerance) {
  const std::vector<double> times = pogo::sweepTimes(t0_s, dt_s, t1_s);
  pogo::Overrides overrides;
  overrides.fmin_hz = fmin_hz;
  overrides.fmax_hz = fmax_hz;
  overrides.fit_order = fit_order;
  overrides.fit_tolerance = fit_tolerance;
  py::gil_scoped_release release;
  return pogo::analyzeSweep(vehicle, times, overrides);
}

/// Per tracked mode and time of the sweep (n_modes x n_times): the value, NaN where the mode
/// is not tracked.
RealArray modeGrid(const pogo::SweepResult& r, double (pogo::Root::*value)() const) {
  const auto modes = static_cast<py::ssize_t>(r.modes.size());
  const auto times = static_cast<py::ssize_t>(r.steps.size());
  RealArray out({modes, times});
  double* p = out.mutable_data();
  std::fill(p, p + modes * times, std::numeric_limits<double>::quiet_NaN());
  for (py::ssize_t i = 0; i < modes; ++i) {
    for (const pogo::TrackPoint& point : r.modes[static_cast<std::size_t>(i)].points) {
      p[i * times + point.step] = (point.root.*value)();
    }
  }
  return out;
}

template <typename T, typename F>
std::vector<T> pointValues(const pogo::TrackedMode& m, F value) {
  std::vector<T> out;
  out.reserve(m.points.size());
  for (const pogo::TrackPoint& p : m.points) out.push_back(value(p));
  return out;
}

std::string originKind(const pogo::TrackedMode& m) {
  if (!m.named()) return "";
  return m.feed_origin ? "feed" : "structure";
}

void bindScheduledVehicle(py::module_& m) {
  py::class_<model::ScheduledVehicle>(m, "ScheduledVehicle", R"doc(
A vehicle along the flight: a vehicle file whose structure, propulsion or pogo scalars are
tables {time: [...], value: [...]} over flight time (interpolated linearly).

Made by lvstab.load(path) for such a file; lvstab.pogo_sweep takes it, and at(t) gives the
frozen Vehicle at one flight time.)doc")
      .def_property_readonly("source", &model::ScheduledVehicle::source,
                             "The file the vehicle was read from.")
      .def_property_readonly(
          "time_range", [](const model::ScheduledVehicle& v) { return v.timeRange(); },
          "(first, last) flight time (s) at which every table is defined.")
      .def_property_readonly(
          "knot_times", [](const model::ScheduledVehicle& v) { return realVector(v.knotTimes()); },
          "Every table's times inside time_range, sorted (float64, s).")
      .def_property_readonly("scheduled_fields", &model::ScheduledVehicle::scheduledFields,
                             "Field paths of the tables, in file order.")
      .def("at", &model::ScheduledVehicle::at, py::arg("time"), R"doc(
The frozen Vehicle at flight time `time` (s), exactly what a file holding the interpolated
numbers would give. Raises InputError outside time_range.)doc")
      .def("__repr__", [](const model::ScheduledVehicle& v) {
        return fmt::format("<lvstab.ScheduledVehicle from {}, t = {}..{} s>", v.source(),
                           v.timeRange().first, v.timeRange().second);
      });
}

void bindTrackedMode(py::module_& m) {
  py::class_<pogo::TrackedMode>(m, "TrackedMode", R"doc(
One coupled mode followed through the sweep by continuation in time (pogo/sweep.h): its
points are consecutive times.)doc")
      .def_readonly("id", &pogo::TrackedMode::id, "1, 2, ... in order of appearance.")
      .def_readonly("name", &pogo::TrackedMode::name,
                    "The uncoupled root it continues from ('' if never named).")
      .def_property_readonly("origin_kind", &originKind, "'feed', 'structure' or ''.")
      .def_property_readonly(
          "steps",
          [](const pogo::TrackedMode& t) {
            return intVector(pointValues<long long>(
                t, [](const pogo::TrackPoint& p) { return static_cast<long long>(p.step); }));
          },
          "Index of each point into PogoSweepResult.times_s (int64, consecutive).")
      .def_property_readonly(
          "time_s",
          [](const pogo::TrackedMode& t) {
            return realVector(
                pointValues<double>(t, [](const pogo::TrackPoint& p) { return p.time_s; }));
          },
          "Flight times of the points (float64, s).")
      .def_property_readonly(
          "eigenvalues",
          [](const pogo::TrackedMode& t) {
            return complexVector(
                pointValues<Complex>(t, [](const pogo::TrackPoint& p) { return p.root.s; }));
          },
          "The root at each time (complex128, rad/s).")
      .def_property_readonly(
          "frequency_hz",
          [](const pogo::TrackedMode& t) {
            return realVector(pointValues<double>(
                t, [](const pogo::TrackPoint& p) { return p.root.frequencyHz(); }));
          },
          "Frequency at each time (float64, Hz).")
      .def_property_readonly(
          "damping_ratio",
          [](const pogo::TrackedMode& t) {
            return realVector(pointValues<double>(
                t, [](const pogo::TrackPoint& p) { return p.root.dampingRatio(); }));
          },
          "Damping ratio -Re s / |s| at each time (float64; < 0: growing).")
      .def_property_readonly(
          "in_band",
          [](const pogo::TrackedMode& t) {
            return boolVector(pointValues<bool>(
                t, [](const pogo::TrackPoint& p) { return p.root.kind == pogo::RootKind::kBand; }));
          },
          "Whether the root is in the analysis band at each time (bool).")
      .def_property_readonly(
          "gain_margin",
          [](const pogo::TrackedMode& t) {
            return realVector(pointValues<double>(t, [](const pogo::TrackPoint& p) {
              return p.margins && p.margins->gain.found ? p.margins->gain.value
                                                        : std::numeric_limits<double>::quiet_NaN();
            }));
          },
          "Gain margin g* at each time (float64; NaN where none was found).")
      .def_property_readonly(
          "mac_with_previous",
          [](const pogo::TrackedMode& t) {
            return realVector(pointValues<double>(
                t, [](const pogo::TrackPoint& p) { return p.mac_with_previous; }));
          },
          "MAC of the null vector with the previous point's (1 at the first).")
      .def_readonly("min_damping_ratio", &pogo::TrackedMode::min_damping_ratio)
      .def_readonly("min_damping_time_s", &pogo::TrackedMode::min_damping_time_s)
      .def_property_readonly(
          "first_growth_time_s",
          [](const pogo::TrackedMode& t) { return optionalFloat(t.first_growth_time_s); },
          "First time with Re s > 0, or None.")
      .def_readonly("min_mac", &pogo::TrackedMode::min_mac)
      .def("__repr__", [](const pogo::TrackedMode& t) {
        return fmt::format("<lvstab.TrackedMode {} '{}', {} times>", t.id, t.name, t.points.size());
      });
}

void bindCoalescence(py::module_& m) {
  py::class_<pogo::Coalescence>(m, "Coalescence", R"doc(
A feed mode within coalescence_share (5 %) of a structure mode's frequency over a run of
consecutive times.)doc")
      .def_readonly("feed_mode", &pogo::Coalescence::feed_mode, "TrackedMode id.")
      .def_readonly("structure_mode", &pogo::Coalescence::structure_mode, "TrackedMode id.")
      .def_readonly("start_time_s", &pogo::Coalescence::start_time_s)
      .def_readonly("end_time_s", &pogo::Coalescence::end_time_s)
      .def_readonly("closest_time_s", &pogo::Coalescence::closest_time_s)
      .def_readonly("closest_share", &pogo::Coalescence::closest_share,
                    "|f_feed - f_structure| / f_structure at the closest time.")
      .def_readonly("frequency_hz", &pogo::Coalescence::frequency_hz,
                    "The structure mode's frequency at the closest time.");
}

void bindSweepResult(py::module_& m) {
  py::class_<PogoSweep>(m, "PogoSweepResult", R"doc(
The POGO sweep of lvstab.pogo_sweep: the exact analysis at every time, the coupled modes
tracked from time to time, coalescences, the first growth.)doc")
      .def_property_readonly(
          "times_s",
          [](const PogoSweep& s) {
            std::vector<double> t;
            for (const pogo::SweepStep& step : s.result.steps) t.push_back(step.time_s);
            return realVector(t);
          },
          "The flight times (float64, s).")
      .def_property_readonly(
          "stable",
          [](const PogoSweep& s) {
            std::vector<bool> v;
            for (const pogo::SweepStep& step : s.result.steps) v.push_back(step.result.stable);
            return boolVector(v);
          },
          "Per time: no root found grows (bool).")
      .def_property_readonly(
          "step_status",
          [](const PogoSweep& s) {
            std::vector<std::string> v;
            for (const pogo::SweepStep& step : s.result.steps) {
              v.emplace_back(pogo::toString(step.result.status));
            }
            return v;
          },
          "Per time: 'ok', 'incomplete', 'not converged' or 'failed'.")
      .def_property_readonly(
          "fit_iterations",
          [](const PogoSweep& s) {
            std::vector<long long> v;
            for (const pogo::SweepStep& step : s.result.steps) v.push_back(step.fit_iterations);
            return intVector(v);
          },
          "Per time: pole relocations of the warm-started fit (int64).")
      .def_property_readonly(
          "modes", [](const PogoSweep& s) { return s.result.modes; },
          "The tracked modes (list of TrackedMode), in order of appearance.")
      .def_property_readonly(
          "mode_ids",
          [](const PogoSweep& s) {
            std::vector<long long> v;
            for (const pogo::TrackedMode& t : s.result.modes) v.push_back(t.id);
            return intVector(v);
          },
          "The ids of the tracked modes (int64), the rows of frequency_hz / damping_ratio.")
      .def_property_readonly(
          "mode_names",
          [](const PogoSweep& s) {
            std::vector<std::string> v;
            for (const pogo::TrackedMode& t : s.result.modes) v.push_back(t.name);
            return v;
          },
          "The names of the tracked modes ('' if never named).")
      .def_property_readonly(
          "frequency_hz",
          [](const PogoSweep& s) { return modeGrid(s.result, &pogo::Root::frequencyHz); },
          "float64 (n_modes, n_times), Hz; NaN where a mode is not tracked.")
      .def_property_readonly(
          "damping_ratio",
          [](const PogoSweep& s) { return modeGrid(s.result, &pogo::Root::dampingRatio); },
          "float64 (n_modes, n_times); NaN where a mode is not tracked.")
      .def_property_readonly(
          "coalescences", [](const PogoSweep& s) { return s.result.coalescences; },
          "Feed-structure frequency coalescences (list of Coalescence).")
      .def_property_readonly(
          "first_growth_time_s",
          [](const PogoSweep& s) { return optionalFloat(s.result.first_growth_time_s); },
          "The first time any root grows, or None.")
      .def_property_readonly(
          "status", [](const PogoSweep& s) { return std::string(pogo::toString(s.result.status)); },
          "The worst status over the times (as the CLI's JSON).")
      .def_property_readonly(
          "status_time_s", [](const PogoSweep& s) { return optionalFloat(s.result.status_time_s); },
          "The first time the worst status occurred, or None.")
      .def_property_readonly("mean_fit_iterations",
                             [](const PogoSweep& s) { return s.result.meanFitIterations(); })
      .def_property_readonly(
          "band_hz",
          [](const PogoSweep& s) {
            return std::make_pair(s.options.band.fmin_hz, s.options.band.fmax_hz);
          },
          "(fmin, fmax) of the analysis band, Hz.")
      .def_property_readonly(
          "seconds", [](const PogoSweep& s) { return s.result.seconds; }, "Wall time of the sweep.")
      .def(
          "to_dict", [](const PogoSweep& s) { return toPython(report::sweepJson(s.result)); },
          "The sweep as `lvstab pogo MODEL --sweep T0:DT:T1 --json` writes it (the same writer; "
          "only the 'seconds' wall times differ).")
      .def("brief_report", [](const PogoSweep& s) { return s.result.briefReport(); })
      .def("__repr__", [](const PogoSweep& s) {
        return "<lvstab.PogoSweepResult " + s.result.briefReport() + ">";
      });
}

constexpr const char* kSweepDoc = R"doc(
POGO sweep along the flight, as `lvstab pogo MODEL --sweep T0:DT:T1`: the exact method at
t0, t0 + dt, ..., t1 (s), warm-started from time to time, the coupled modes tracked by
continuation (not by sorting on frequency), coalescences of feed and structure modes, the
first growth.

vehicle: a ScheduledVehicle (lvstab.load of a file with tables over time) or a Vehicle (the
same vehicle at every time). fmin_hz, fmax_hz, fit_order, fit_tolerance: override the file's
pogo section (None: keep). Returns a PogoSweepResult. Raises InputError for bad times (dt <=
0, t1 < t0, more than 100000 times, outside the tables), bad options or a bad vehicle; a
numerical failure is the result's status.)doc";

}  // namespace

void bindSweep(py::module_& m) {
  bindScheduledVehicle(m);
  bindTrackedMode(m);
  bindCoalescence(m);
  bindSweepResult(m);
  m.def(
      "pogo_sweep",
      [](const model::ScheduledVehicle& vehicle, double t0, double dt, double t1,
         std::optional<double> fmin_hz, std::optional<double> fmax_hz, std::optional<int> fit_order,
         std::optional<double> fit_tolerance) {
        return runSweep(vehicle, t0, dt, t1, fmin_hz, fmax_hz, fit_order, fit_tolerance);
      },
      py::arg("vehicle"), py::arg("t0"), py::arg("dt"), py::arg("t1"), py::kw_only(),
      py::arg("fmin_hz") = py::none(), py::arg("fmax_hz") = py::none(),
      py::arg("fit_order") = py::none(), py::arg("fit_tolerance") = py::none(), kSweepDoc);
  m.def(
      "pogo_sweep",
      [](const model::Vehicle& vehicle, double t0, double dt, double t1,
         std::optional<double> fmin_hz, std::optional<double> fmax_hz, std::optional<int> fit_order,
         std::optional<double> fit_tolerance) {
        return runSweep(vehicle, t0, dt, t1, fmin_hz, fmax_hz, fit_order, fit_tolerance);
      },
      py::arg("vehicle"), py::arg("t0"), py::arg("dt"), py::arg("t1"), py::kw_only(),
      py::arg("fmin_hz") = py::none(), py::arg("fmax_hz") = py::none(),
      py::arg("fit_order") = py::none(), py::arg("fit_tolerance") = py::none());
}

}  // namespace lvstab::python
