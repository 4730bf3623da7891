// lvstab — the POGO sweep of a whole vehicle along the flight: what `lvstab pogo MODEL --sweep
// T0:DT:T1` and lvstab.pogo_sweep do, as one library call.
//
// The options are those of the vehicle at the first time (its `pogo:` settings with the
// overrides applied, pogo::resolveOptions), with the exact method; the coupled problem of each
// time is that of the vehicle at that time (pogo::coupledProblem), and pogo::sweep tracks the
// modes from time to time (lvstab/pogo/sweep.h).
//
//   const model::ScheduledVehicle v = model::ScheduledVehicle::load("stage1_pogo_sweep.yaml");
//   const pogo::VehicleSweep s = pogo::analyzeSweep(v, pogo::sweepTimes(0.0, 10.0, 140.0));
//   std::cout << s.result.briefReport();
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/sweep.h"

namespace lvstab::pogo {

/// A sweep of a vehicle and what it ran with.
struct VehicleSweep {
  SweepResult result;
  /// The options of every time: the vehicle's at the first time with the overrides, the exact
  /// method.
  PogoOptions options;
  std::string name;  ///< the vehicle's name at the first time (model::Vehicle::name)
};

/// Called after each time: (times done, times in all, the time) — SweepOptions::progress.
using SweepProgress = std::function<void(int, int, double)>;

/// The sweep of a vehicle along the flight at `times_s` (strictly increasing; e.g.
/// pogo::sweepTimes), the margins of overrides.margins (default: the band's) at every time.
/// Throws InputError when overrides.method is set to another method than the exact one, for
/// invalid options or times, and as ScheduledVehicle::at for a time outside its range.
VehicleSweep analyzeSweep(const model::ScheduledVehicle& vehicle,
                          const std::vector<double>& times_s, const Overrides& overrides = {},
                          const SweepProgress& progress = {});

/// The same for a vehicle that does not change along the flight (the same problem at every
/// time).
VehicleSweep analyzeSweep(const model::Vehicle& vehicle, const std::vector<double>& times_s,
                          const Overrides& overrides = {}, const SweepProgress& progress = {});

}  // namespace lvstab::pogo
