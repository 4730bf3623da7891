// lvstab flight — short-period (attitude) dynamics of a flexible launch vehicle under thrust
// vector control (seed 002, DESIGN.md section 2). See docs/flight.md.
#pragma once

#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/coupled_equations.h"
#include "lvstab/flight/equations.h"
#include "lvstab/flight/flight_model.h"
#include "lvstab/flight/flight_reader.h"
#include "lvstab/flight/loop_analysis.h"
#include "lvstab/flight/schedule.h"
#include "lvstab/flight/time_response.h"
