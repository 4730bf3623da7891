// lvstab — rational fitting of matrix-valued frequency responses (umbrella header).
#pragma once

#include "lvstab/fit/frequency_response.h"
#include "lvstab/fit/order_selection.h"
#include "lvstab/fit/rational_model.h"
#include "lvstab/fit/response_csv.h"
#include "lvstab/fit/sampled_fit.h"
#include "lvstab/fit/vector_fit.h"
