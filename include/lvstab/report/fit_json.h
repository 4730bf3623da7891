// lvstab — the JSON document of a rational fit, written by `lvstab fit --json`.
#pragma once

#include <nlohmann/json.hpp>

#include "lvstab/fit/rational_model.h"
#include "lvstab/fit/vector_fit.h"

namespace lvstab::report {

/// {"order", "outcome": {code, detail, message, usable}, "poles": [[re, im], ...],
/// "residues": [pole][entry] = [re, im], "D", "E", "rms_error", "relative_rms_error",
/// "worst_relative_error", "entry_relative_rms_error", "iterations", "converged", "status",
/// "usable", "iteration", "claimed_relative_error", "evaluated_relative_error", "message",
/// "residue_condition_number", "pole_condition_number"}. Poles in rad/s.
nlohmann::json fitJson(const fit::RationalModel& model, const fit::VectorFitSummary& summary);

}  // namespace lvstab::report
