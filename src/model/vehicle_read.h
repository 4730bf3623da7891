// lvstab model — internal: the sections of a vehicle file read from a Document (whose
// ScheduleMode says how tables over time are read).
#pragma once

#include "lvstab/io/document.h"
#include "lvstab/model/vehicle.h"

namespace lvstab::model::detail {

/// Reads and cross-checks every section; throws as loadVehicle() does.
Vehicle readVehicle(const io::Document& document);

}  // namespace lvstab::model::detail
