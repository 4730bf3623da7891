// lvstab check MODEL — validate a vehicle file and print a summary of what it contains.
//
// Runs every check any command would run on the file: each section's fields and ranges,
// cross-references, the effective mass and the `pogo:` settings (model::loadVehicle), and
// the flight checks that are made per flight time (gimbal aft of the CG, positive-definite
// mass matrix), at model::kFlightCheckTimes times over the tables' range (model::checkFlight).
#include <iostream>

#include <fmt/format.h>

#include "cli_common.h"
#include "command_registry.h"
#include "lvstab/model/flight_analyses.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"

namespace {

using namespace lvstab;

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
         model::checkFlight(vehicle);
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
