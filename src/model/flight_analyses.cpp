// lvstab — the flight analyses of a whole vehicle along the flight
// (lvstab/model/flight_analyses.h).
#include "lvstab/model/flight_analyses.h"

#include <optional>
#include <utility>
#include <vector>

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

/// A wind input needs a velocity (the wind angle of attack is w / V).
bool windInputPossible(flight::ResponseInput input, bool has_velocity) {
  return input == flight::ResponseInput::kAttitudeStep || has_velocity;
}

}  // namespace

PlaneAtTime flightAtTime(const flight::PlaneModel& plane, double time_s,
                         const flight::AnalysisOptions& options,
                         const std::optional<flight::ResponseOptions>& responses) {
  options.validate();
  if (responses) responses->validate();
  PlaneAtTime out{flight::evaluate(plane, time_s), {}, {}};
  out.analysis = flight::analyze(out.frozen, options);
  if (!responses) return out;
  const bool has_velocity = out.frozen.velocity_m_s > 0.0;
  for (const flight::ResponseInput input : kResponseInputs) {
    FlightResponse r{input, std::nullopt};
    if (windInputPossible(input, has_velocity)) {
      r.response = flight::simulate(out.frozen, input, *responses);
    }
    out.responses.push_back(std::move(r));
  }
  return out;
}

CoupledAtTime coupledFlightAtTime(const flight::FlightModel& model, double time_s,
                                  const flight::AnalysisOptions& options,
                                  const std::optional<flight::ResponseOptions>& responses) {
  options.validate();
  if (responses) responses->validate();
  CoupledAtTime out{flight::evaluateCoupled(model, time_s), {}, {}};
  out.analysis = flight::analyzeCoupled(out.frozen, options);
  if (!responses) return out;
  const bool has_velocity =
      out.frozen.pitch.velocity_m_s > 0.0 && out.frozen.yaw.velocity_m_s > 0.0;
  for (const flight::ResponseInput input : kResponseInputs) {
    FlightResponse r{input, std::nullopt};
    if (windInputPossible(input, has_velocity)) {
      r.response = flight::simulateCoupled(out.frozen, input, *responses);
    }
    out.responses.push_back(std::move(r));
  }
  return out;
}

std::vector<CoupledAtTime> coupledFlightSweep(const flight::FlightModel& model,
                                              const std::vector<double>& times_s,
                                              const flight::AnalysisOptions& options) {
  options.validate();
  std::vector<CoupledAtTime> out;
  out.reserve(times_s.size());
  flight::AnalysisWorkspace workspace;
  for (const double time : times_s) {
    CoupledAtTime one{flight::evaluateCoupled(model, time), {}, {}};
    one.analysis = flight::analyzeCoupled(one.frozen, options, workspace);
    out.push_back(std::move(one));
  }
  return out;
}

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
