// lvstab — the flight analyses of a whole vehicle along the flight
// (lvstab/model/flight_analyses.h).
#include "lvstab/model/flight_analyses.h"

#include <optional>
#include <utility>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/coupled_equations.h"
#include "lvstab/flight/equations.h"

namespace lvstab::model {

namespace {

/// `times` times evenly over [range.first, range.second] (ends included), or 0 s without a
/// range.
std::vector<double> checkTimes(const std::optional<std::pair<double, double>>& range, int times) {
  if (!range) return {0.0};
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(times));
  for (int i = 0; i < times; ++i) {
    const double fraction = static_cast<double>(i) / (times - 1);
    out.push_back(range->first + fraction * (range->second - range->first));
  }
  return out;
}

/// evaluate() and the mass matrix, as the flight analysis does at one time.
void checkPlaneAt(const flight::PlaneModel& plane, double time_s) {
  const flight::FrozenPlane frozen = flight::evaluate(plane, time_s);
  (void)flight::airframeStateSpace(flight::buildEquations(frozen));
}

/// The coupled form (flight.coupled: true) at one time: evaluateCoupled and its equations.
void checkCoupledAt(const flight::FlightModel& model, double time_s) {
  const flight::FrozenCoupled f = flight::evaluateCoupled(model, time_s);
  (void)flight::coupledAirframeStateSpace(
      flight::buildCoupledEquations(f.pitch, f.yaw, f.roll, f.couplings));
}

}  // namespace

std::vector<flight::LoopAnalysis> flightSweep(const flight::PlaneModel& plane,
                                              const std::vector<double>& times_s,
                                              const flight::AnalysisOptions& options) {
  options.validate();
  std::vector<flight::LoopAnalysis> out;
  out.reserve(times_s.size());
  flight::AnalysisWorkspace workspace;
  for (const double time : times_s) {
    out.push_back(flight::analyze(flight::evaluate(plane, time), options, workspace));
  }
  return out;
}

void checkFlight(const Vehicle& vehicle, int times) {
  if (!vehicle.flight) return;
  if (times < 2) {
    throw InputError(fmt::format("checkFlight: expected at least 2 times, found {}", times));
  }
  if (vehicle.flight->coupled) {
    for (double t : checkTimes(flight::coupledTimeRange(*vehicle.flight), times)) {
      checkCoupledAt(*vehicle.flight, t);
    }
  }
  for (const flight::PlaneModel& plane : vehicle.flight->planes) {
    for (double t : checkTimes(plane.timeRange(), times)) checkPlaneAt(plane, t);
  }
}

}  // namespace lvstab::model
