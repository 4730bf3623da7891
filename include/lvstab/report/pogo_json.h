// lvstab — the JSON document of a POGO result, shared by `lvstab pogo --json` and the Python
// module's PogoResult.to_dict().
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "lvstab/model/pogo_analysis.h"

#include "lvstab/pogo/analysis.h"

namespace lvstab::report {

/// {"method", "band_hz", "stable", "status", "message", "eigenvalues": [{"real", "imag",
/// "frequency_hz", "damping_ratio", "stable", "residual", "kind", "in_band", "dominated_by",
/// "structure_share", "converged"}, ...], "timing_s": {"fast", "exact", "direct"}, and by
/// method "fit", "completeness", "max_band_residual", "max_fast_vs_exact", "comparison",
/// "direct_found", "direct_missed"}. SI units (rad/s, Hz, s).
nlohmann::json pogoResultJson(const pogo::PogoResult& result);

/// The lumping checks of a vehicle analysis: [{"feedline_index", "segments", ...}].
nlohmann::json lumpingJson(const std::vector<propulsion::LumpingCheck>& checks);

/// What `lvstab pogo --json` writes (without the total time): the result and the lumping.
nlohmann::json vehicleAnalysisJson(const pogo::VehicleAnalysis& analysis);

}  // namespace lvstab::report
