// lvstab — the JSON document of the sensitivities, shared by `lvstab sensitivity --json` and
// the Python bindings.
#pragma once

#include <nlohmann/json.hpp>

#include "lvstab/uncertainty/sensitivity.h"

namespace lvstab::report {

/// {"stable", "roots": [{"s": [re, im], "frequency_hz", "damping_ratio", "parameters":
/// [{"path", "value", "ok", "ds_dp": [re, im], "dzeta_dp", "dfreq_hz_dp", "normalized_zeta"}
/// or {"path", "value", "ok": false, "message"}]}]}. SI units (rad/s, Hz) per unit of p.
nlohmann::json sensitivityJson(const uncertainty::SensitivityResult& result);

}  // namespace lvstab::report
