#include "lvstab/model/pogo_sweep.h"

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::pogo {

namespace {

using VehicleAtTime = std::function<model::Vehicle(double)>;

/// The options of the sweep: the vehicle's at the first time with the overrides, the exact
/// method.
PogoOptions sweepOptions(const model::Vehicle& first, const Overrides& overrides) {
  if (overrides.method && *overrides.method != Method::kExact) {
    throw InputError(
        fmt::format("method: the sweep runs the exact method: expected exact, found {}",
                    toString(*overrides.method)));
  }
  PogoOptions options = resolveOptions(first, overrides);
  options.method = Method::kExact;
  return options;
}

VehicleSweep sweepVehicle(const VehicleAtTime& vehicle_at, const std::vector<double>& times_s,
                          const Overrides& overrides, const SweepProgress& progress,
                          bool constant_impedance) {
  SweepOptions so;
  so.times_s = times_s;
  so.progress = progress;
  so.constant_impedance = constant_impedance;
  so.validate();  // the times first: the vehicle is read at the first one
  const model::Vehicle first = vehicle_at(times_s.front());
  VehicleSweep out;
  out.name = first.name;
  out.options = sweepOptions(first, overrides);
  so.margins = out.options.margins;
  out.result = sweep([&](double t) { return coupledProblem(vehicle_at(t)); }, out.options, so);
  return out;
}

/// R(s) is the same at every time when no field of the propulsion section (R) or of the pogo
/// section (the band the fit is made for) is a table.
bool impedanceIsConstant(const model::ScheduledVehicle& vehicle) {
  for (const std::string& field : vehicle.scheduledFields()) {
    if (field.starts_with("propulsion.") || field.starts_with("pogo.")) return false;
  }
  return true;
}

}  // namespace

VehicleSweep analyzeSweep(const model::ScheduledVehicle& vehicle,
                          const std::vector<double>& times_s, const Overrides& overrides,
                          const SweepProgress& progress) {
  return sweepVehicle([&vehicle](double t) { return vehicle.at(t); }, times_s, overrides, progress,
                      impedanceIsConstant(vehicle));
}

VehicleSweep analyzeSweep(const model::Vehicle& vehicle, const std::vector<double>& times_s,
                          const Overrides& overrides, const SweepProgress& progress) {
  return sweepVehicle([&vehicle](double) { return vehicle; }, times_s, overrides, progress, true);
}

}  // namespace lvstab::pogo
