// lvstab flight — reading the `flight` section of a vehicle file.
//
// The section is one plane model (pitch), or a map with `pitch:` and/or `yaw:`, each a plane
// model. See docs/flight.md for every key. Unknown keys are errors; every problem is recorded
// with its field path (e.g. `flight.bending[0].at`) and reading goes on.
#pragma once

#include <optional>

#include "lvstab/flight/flight_model.h"
#include "lvstab/io/document.h"

namespace lvstab::flight {

/// Reads the section; returns nullopt when any problem was recorded in it (the caller then
/// calls Document::throwIfProblems()).
std::optional<FlightModel> readFlight(const io::NodeView& section);

}  // namespace lvstab::flight
