// lvstab flight — a scalar given as a constant or as a table over flight time.
//
// The table type and its reading are shared by every section of the model file: see
// lvstab/io/schedule.h. This header keeps the flight module's name for it.
#pragma once

#include "lvstab/io/schedule.h"

namespace lvstab::flight {

using Scheduled = io::Scheduled;

}  // namespace lvstab::flight
