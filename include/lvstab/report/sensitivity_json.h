// lvstab — the JSON document of the sensitivities, shared by `lvstab sensitivity --json` and
// the Python bindings.
#pragma once

#include <nlohmann/json.hpp>

#include "lvstab/uncertainty/flight_sensitivity.h"
#include "lvstab/uncertainty/sensitivity.h"

namespace lvstab::report {

/// {"stable", "roots": [{"s": [re, im], "frequency_hz", "damping_ratio", "parameters":
/// [{"path", "value", "ok", "ds_dp": [re, im], "dzeta_dp", "dfreq_hz_dp", "normalized_zeta"}
/// or {"path", "value", "ok": false, "message"}]}]}. SI units (rad/s, Hz) per unit of p.
nlohmann::json sensitivityJson(const uncertainty::SensitivityResult& result);

/// {"time_s", "closed_loop_stable", "parameters": [{"path", "value", "ok", "message"}],
/// "poles": [{"s": [re, im], "frequency_hz", "damping_ratio", "ds_dp": [[re, im] | null per
/// parameter], "dzeta_dp": [...]}], "margins": [{"name", "value", "d_dp": [...]}]}; null where a
/// parameter failed or a margin is absent.
nlohmann::json flightSensitivityJson(const uncertainty::FlightSensitivityResult& result);

}  // namespace lvstab::report
