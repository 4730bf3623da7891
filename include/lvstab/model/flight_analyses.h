// lvstab — the flight analyses of a whole vehicle along the flight, each one library call: the
// checks of every flight time (`lvstab check`) and the loop analysis at every time of a sweep
// (`lvstab flight --sweep`, `lvstab report --sweep`, lvstab.flight_sweep).
//
//   const model::Vehicle v = model::loadVehicle("examples/greensite_lv.yaml");
//   model::checkFlight(v);  // InputError at the first time that fails
//   const std::vector<flight::LoopAnalysis> s =
//       model::flightSweep(model::flightPlane(v, "pitch"), {0.0, 10.0, 20.0});
#pragma once

#include <vector>

#include "lvstab/flight/flight_model.h"
#include "lvstab/flight/loop_analysis.h"
#include "lvstab/model/vehicle.h"

namespace lvstab::model {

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
