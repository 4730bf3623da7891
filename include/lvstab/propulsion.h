// lvstab — propulsion module: feed-system model, velocity impedance R(s), reader,
// effective-mass check and propulsion-only modes.
#pragma once

#include "lvstab/propulsion/effective_mass.h"
#include "lvstab/propulsion/feed_system.h"
#include "lvstab/propulsion/reader.h"
#include "lvstab/propulsion/state_space.h"
