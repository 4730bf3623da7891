// lvstab — the structural and flight analyses of a whole vehicle (the POGO one is in
// lvstab/model/pogo_analysis.h). The command line, the tests and the bindings call these;
// they check that the vehicle has the section the analysis needs.
//
//   const model::Vehicle v = model::loadVehicle("examples/stage1_60s.yaml");
//   const structure::ModalResult modes = model::structuralModes(v, 100.0);
//   const flight::PlaneModel& pitch = model::flightPlane(v, "pitch");
#pragma once

#include <string>

#include "lvstab/flight/flight_model.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/structure/modal_analysis.h"

namespace lvstab::model {

/// The modes of the vehicle's structure up to cutoff_hz (every mode when infinite). Throws
/// InputError when the vehicle has no structure, or when every mode of a structure beyond
/// the dense limit is asked for.
structure::ModalResult structuralModes(const Vehicle& vehicle, double cutoff_hz);

/// The flight plane named "pitch" or "yaw" ("" the first one of the file). Throws InputError
/// when the vehicle has no flight section or not that plane.
const flight::PlaneModel& flightPlane(const Vehicle& vehicle, const std::string& plane);

}  // namespace lvstab::model
