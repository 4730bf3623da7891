// lvstab check MODEL — validate a vehicle file and print a summary of what it contains.
//
// Runs every check any command would run on the file: each section's fields and ranges,
// cross-references, the effective mass and the `pogo:` settings (model::loadVehicle), and
// the flight checks that are made per flight time (gimbal aft of the CG, positive-definite
// mass matrix), at kFlightCheckTimes times over the tables' range.
#include <iostream>

#include <fmt/format.h>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/flight.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"

namespace {

using namespace lvstab;

/// Flight times at which a scheduled flight model is checked (ends included).
constexpr int kFlightCheckTimes = 201;

/// evaluate() and the mass matrix, as `flight` does at one time; throws InputError.
void checkFlightAt(const flight::PlaneModel& plane, double time_s) {
  const flight::FrozenPlane frozen = flight::evaluate(plane, time_s);
  (void)flight::airframeStateSpace(flight::buildEquations(frozen));
}

/// The coupled form (flight.coupled: true) at one time: evaluateCoupled and its equations.
void checkCoupledAt(const flight::FlightModel& model, double time_s) {
  const flight::FrozenCoupled f = flight::evaluateCoupled(model, time_s);
  (void)flight::coupledAirframeStateSpace(
      flight::buildCoupledEquations(f.pitch, f.yaw, f.roll, f.couplings));
}

void checkCoupled(const flight::FlightModel& model) {
  const std::optional<std::pair<double, double>> range = flight::coupledTimeRange(model);
  if (!range) {
    checkCoupledAt(model, 0.0);
    return;
  }
  for (int i = 0; i < kFlightCheckTimes; ++i) {
    const double fraction = static_cast<double>(i) / (kFlightCheckTimes - 1);
    checkCoupledAt(model, range->first + fraction * (range->second - range->first));
  }
}

void checkFlight(const model::Vehicle& vehicle) {
  if (!vehicle.flight) return;
  if (vehicle.flight->coupled) checkCoupled(*vehicle.flight);
  for (const flight::PlaneModel& plane : vehicle.flight->planes) {
    const std::optional<std::pair<double, double>> range = plane.timeRange();
    if (!range) {
      checkFlightAt(plane, 0.0);
      continue;
    }
    for (int i = 0; i < kFlightCheckTimes; ++i) {
      const double fraction = static_cast<double>(i) / (kFlightCheckTimes - 1);
      checkFlightAt(plane, range->first + fraction * (range->second - range->first));
    }
  }
}

const bool kRegistered = cli::registerCommand(
    {"check", 10, [](CLI::App& app) -> cli::CommandRunner {
       CLI::App* command = app.add_subcommand(
           "check",
           "Validate a vehicle model file (every section, ranges, cross-references, "
           "effective-mass consistency, pogo settings, flight checks at every time) and print "
           "a summary");
       auto model_path = std::make_shared<std::string>();
       cli::addModelArgument(*command, *model_path);
       return [model_path]() {
         // A scheduled model is checked at every knot time of its tables by load().
         const model::ScheduledVehicle scheduled = model::ScheduledVehicle::load(*model_path);
         const model::Vehicle vehicle = scheduled.at(scheduled.timeRange().first);
         checkFlight(vehicle);
         std::cout << *model_path << ": valid\n" << model::summarize(vehicle);
         if (vehicle.flight && vehicle.flight->coupled) {
           std::cout << "flight: coupled three-axis form (pitch, yaw, roll; couplings)\n";
         }
         if (scheduled.isScheduled()) {
           std::cout << fmt::format(
               "schedule: {} table(s) over time in structure/propulsion/pogo, {}-{} s, checked "
               "at each of the {} knot times (summary above at {} s)\n",
               scheduled.scheduledFields().size(), scheduled.timeRange().first,
               scheduled.timeRange().second, scheduled.knotTimes().size(),
               scheduled.timeRange().first);
         }
         return cli::done();
       };
     }});

}  // namespace
