// lvstab — the flight analyses of a whole vehicle along the flight, each one library call: the
// checks of every flight time (`lvstab check`) and the loop analysis at every time of a sweep
// (`lvstab flight --sweep`, `lvstab report --sweep`, lvstab.flight_sweep).
//
//   const model::Vehicle v = model::loadVehicle("examples/greensite_lv.yaml");
//   model::checkFlight(v);  // InputError at the first time that fails
//   const std::vector<flight::LoopAnalysis> s =
//       model::flightSweep(model::flightPlane(v, "pitch"), {0.0, 10.0, 20.0});
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/flight_model.h"
#include "lvstab/flight/loop_analysis.h"
#include "lvstab/flight/time_response.h"
#include "lvstab/model/vehicle.h"

namespace lvstab::model {

/// The inputs of the closed-loop time responses of a frozen-time analysis, in this order.
inline constexpr std::array kResponseInputs{flight::ResponseInput::kAttitudeStep,
                                            flight::ResponseInput::kGust,
                                            flight::ResponseInput::kShear};

/// One closed-loop time response of a frozen-time analysis.
struct FlightResponse {
  flight::ResponseInput input = flight::ResponseInput::kAttitudeStep;
  /// nullopt: skipped (a wind input at velocity 0 gives no wind angle of attack).
  std::optional<flight::TimeResponse> response;
};

/// A plane at one flight time (`lvstab flight --time T`, lvstab.flight): the frozen plane,
/// its loop analysis and, when asked, the closed-loop time responses (of the continuous
/// autopilot, also for a sampled-data one), one per kResponseInputs entry.
struct PlaneAtTime {
  flight::FrozenPlane frozen;
  flight::LoopAnalysis analysis;
  std::vector<FlightResponse> responses;  ///< empty when no response options were given
};

/// flight::evaluate, flight::analyze, then (with `responses`) flight::simulate for each input
/// of kResponseInputs (a wind input is skipped at velocity 0). Throws InputError for invalid
/// options and as flight::evaluate for a time outside the tables.
PlaneAtTime flightAtTime(const flight::PlaneModel& plane, double time_s,
                         const flight::AnalysisOptions& options = {},
                         const std::optional<flight::ResponseOptions>& responses = std::nullopt);

/// The coupled three-axis form (`flight.coupled: true`) at one flight time.
struct CoupledAtTime {
  flight::FrozenCoupled frozen;
  flight::CoupledAnalysis analysis;
  /// With response options: flight::simulateCoupled for each input of kResponseInputs (the
  /// attitude step on every axis, each plane's gust / shear at once; a wind input is skipped
  /// unless both planes have a velocity).
  std::vector<FlightResponse> responses;
};

/// flight::evaluateCoupled, flight::analyzeCoupled, then (with `responses`) the time
/// responses. Throws as flightAtTime.
CoupledAtTime coupledFlightAtTime(
    const flight::FlightModel& model, double time_s, const flight::AnalysisOptions& options = {},
    const std::optional<flight::ResponseOptions>& responses = std::nullopt);

/// The coupled form at every time of a flight-time sweep (`lvstab flight --sweep` of a
/// coupled model), one workspace for the sweep; no time responses.
std::vector<CoupledAtTime> coupledFlightSweep(const flight::FlightModel& model,
                                              const std::vector<double>& times_s,
                                              const flight::AnalysisOptions& options = {});

/// The loop analysis of a plane at every time of a flight-time sweep: flight::analyze of the
/// frozen plane at each time, one workspace for the sweep (the results are those of one
/// analysis per time). Throws InputError for invalid options and as flight::evaluate for a
/// time outside the tables.
std::vector<flight::LoopAnalysis> flightSweep(const flight::PlaneModel& plane,
                                              const std::vector<double>& times_s,
                                              const flight::AnalysisOptions& options = {});

/// Flight times at which checkFlight evaluates a flight model with tables over time (both
/// ends of the tables' range included).
inline constexpr int kFlightCheckTimes = 201;

/// The checks the flight analysis makes per flight time (`lvstab check`): at `times` times
/// evenly over each plane's table range (at 0 s when it has no tables), the frozen plane
/// (gimbal aft of the CG, ...) and the mass matrix of its equations; with `flight.coupled`,
/// the same of the coupled three-axis form over its range. Nothing without a flight section.
/// Throws InputError at the first time that fails, and for fewer than 2 times.
void checkFlight(const Vehicle& vehicle, int times = kFlightCheckTimes);

}  // namespace lvstab::model
