// lvstab — longitudinal structural model, modes, modal damping and reduction (umbrella header).
#pragma once

#include "lvstab/structure/craig_bampton.h"
#include "lvstab/structure/matrix_market.h"
#include "lvstab/structure/modal_analysis.h"
#include "lvstab/structure/modal_damping.h"
#include "lvstab/structure/structural_model.h"
#include "lvstab/structure/structure_reader.h"
