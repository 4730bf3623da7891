// lvstab — Python binding of `lvstab flight MODEL --sweep T0:DT:T1`: lvstab.flight_sweep, the
// short-period analysis of one plane frozen at each flight time, with .to_dict() equal to the
// command's --json (report::flightSweepJson, the same writer).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "binding_common.h"
#include "lvstab/flight.h"
#include "lvstab/model/analyses.h"
#include "lvstab/model/flight_analyses.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/sweep.h"
#include "lvstab/report/flight_json.h"

namespace lvstab::python {

namespace {

struct FlightSweep {
  flight::Plane plane = flight::Plane::kPitch;
  std::vector<flight::LoopAnalysis> results;  ///< one per time
};

/// As the command: the plane (model::flightPlane: "" the file's first), the grid of
/// pogo::sweepTimes, model::flightSweep.
FlightSweep runFlightSweep(const model::Vehicle& vehicle, double t0_s, double dt_s, double t1_s,
                           const std::optional<std::string>& plane_name, int points) {
  const flight::PlaneModel& plane = model::flightPlane(vehicle, plane_name.value_or(""));
  flight::AnalysisOptions options;
  options.points = points;
  options.validate();
  const std::vector<double> times = pogo::sweepTimes(t0_s, dt_s, t1_s);
  FlightSweep out;
  out.plane = plane.plane;
  py::gil_scoped_release release;
  out.results = model::flightSweep(plane, times, options);
  return out;
}

RealArray marginArray(const FlightSweep& s, std::optional<double> flight::LoopAnalysis::*member) {
  std::vector<double> v;
  v.reserve(s.results.size());
  for (const flight::LoopAnalysis& r : s.results) {
    v.push_back((r.*member).value_or(std::numeric_limits<double>::quiet_NaN()));
  }
  return realVector(v);
}

constexpr const char* kFlightSweepDoc = R"doc(
Short-period stability of one plane frozen at t0, t0 + dt, ..., t1 (s), as `lvstab flight
MODEL --sweep T0:DT:T1`. plane: 'pitch' or 'yaw' (default: the first in the file); points:
the frequency grid of the Nyquist analysis. vehicle: a Vehicle or a ScheduledVehicle (the
flight section keeps its own tables). Returns a FlightSweepResult (.to_dict() equals the
command's --json). Raises InputError without a flight section, for a missing plane or bad
times.)doc";

}  // namespace

void bindFlightSweep(py::module_& m) {
  py::class_<FlightSweep>(m, "FlightSweepResult", R"doc(
The short-period analysis along the flight (lvstab.flight_sweep): one FlightResult per time
and the margins as arrays (NaN where a margin does not exist).)doc")
      .def_property_readonly(
          "plane", [](const FlightSweep& s) { return std::string(flight::planeName(s.plane)); })
      .def_property_readonly(
          "times_s",
          [](const FlightSweep& s) {
            std::vector<double> t;
            for (const flight::LoopAnalysis& r : s.results) t.push_back(r.time_s);
            return realVector(t);
          },
          "The flight times (float64, s).")
      .def_readonly("results", &FlightSweep::results, "A FlightResult per time.")
      .def_property_readonly(
          "closed_loop_stable",
          [](const FlightSweep& s) {
            std::vector<bool> v;
            for (const flight::LoopAnalysis& r : s.results) v.push_back(r.closed_loop_stable);
            return boolVector(v);
          },
          "Per time: eigenvalues and the Nyquist count agree the closed loop is stable (bool).")
      .def_property_readonly("rigid_gain_margin_db",
                             [](const FlightSweep& s) {
                               return marginArray(s, &flight::LoopAnalysis::rigid_gain_margin_db);
                             })
      .def_property_readonly("rigid_phase_margin_deg",
                             [](const FlightSweep& s) {
                               return marginArray(s, &flight::LoopAnalysis::rigid_phase_margin_deg);
                             })
      .def_property_readonly("aero_gain_margin_db",
                             [](const FlightSweep& s) {
                               return marginArray(s, &flight::LoopAnalysis::aero_gain_margin_db);
                             })
      .def_property_readonly("delay_margin_s",
                             [](const FlightSweep& s) {
                               return marginArray(s, &flight::LoopAnalysis::delay_margin_s);
                             })
      .def_property_readonly(
          "status",
          [](const FlightSweep& s) {
            std::vector<std::string> v;
            for (const flight::LoopAnalysis& r : s.results) {
              v.emplace_back(flight::analysisStatusName(r.status));
            }
            return v;
          },
          "Per time: the analysis status (as the JSON's stability.status).")
      .def(
          "to_dict",
          [](const FlightSweep& s) {
            return toPython(report::flightSweepJson(s.plane, s.results));
          },
          "What `lvstab flight MODEL --sweep T0:DT:T1 --json` writes (the same writer).");
  m.def("flight_sweep", &runFlightSweep, py::arg("vehicle"), py::arg("t0"), py::arg("dt"),
        py::arg("t1"), py::kw_only(), py::arg("plane") = py::none(), py::arg("points") = 3000,
        kFlightSweepDoc);
  m.def(
      "flight_sweep",
      [](const model::ScheduledVehicle& vehicle, double t0, double dt, double t1,
         const std::optional<std::string>& plane, int points) {
        return runFlightSweep(vehicle.at(vehicle.timeRange().first), t0, dt, t1, plane, points);
      },
      py::arg("vehicle"), py::arg("t0"), py::arg("dt"), py::arg("t1"), py::kw_only(),
      py::arg("plane") = py::none(), py::arg("points") = 3000);
}

}  // namespace lvstab::python
