// lvstab — the JSON document of a POGO result, shared by `lvstab pogo --json` and the Python
// module's PogoResult.to_dict().
#pragma once

#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "lvstab/model/pogo_analysis.h"

#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/sweep.h"

namespace lvstab::report {

/// {"method", "band_hz", "stable", "status", "message", "eigenvalues": [{"real", "imag",
/// "frequency_hz", "damping_ratio", "stable", "residual", "kind", "in_band", "dominated_by",
/// "structure_share", "converged", "margins"}, ...], "timing_s": {"fast", "exact", "direct"}, and
/// by method "fit", "completeness", "max_band_residual", "max_fast_vs_exact", "comparison",
/// "direct_found", "direct_missed"}. SI units (rad/s, Hz, s).
nlohmann::json pogoResultJson(const pogo::PogoResult& result);

/// The margins of one root: null, or {"gain": {"found", "steps", "gain",
/// "neutral_frequency_hz", "message" (when not found)}, "phase": {... "phase_rad" ...},
/// "damping": {... "damping_factor" ...}} (the factors g*, phi*, c* of pogo/margins.h).
nlohmann::json marginsJson(const std::optional<pogo::RootMargins>& margins);

/// The lumping checks of a vehicle analysis: [{"feedline_index", "segments", ...}].
nlohmann::json lumpingJson(const std::vector<propulsion::LumpingCheck>& checks);

/// What `lvstab pogo --sweep --json` writes: {"times_s", "status", "status_time_s",
/// "first_growth_time_s", "mean_fit_iterations", "steps": [{"time_s", "status", "message",
/// "stable", "fit_iterations", "completeness": {...}, "roots": [{..., "mode", "margins"}]}],
/// "modes": [{"id", "name", "origin_kind", "time_s", "frequency_hz", "damping_ratio",
/// "uncoupled_frequency_hz", "uncoupled_damping_ratio", "gain_margin", "min_damping_ratio",
/// "min_damping_time_s", "first_growth_time_s", "min_mac"}], "coalescences": [{"feed_mode",
/// "structure_mode", "start_time_s", "end_time_s", "closest_time_s", "closest_share",
/// "frequency_hz", "coupled_share"}]}; null where none. The uncoupled values are those of
/// TrackPoint::uncoupled_s (null before the mode is named), "coupled_share" is
/// Coalescence::coupled_share.
nlohmann::json sweepJson(const pogo::SweepResult& sweep);

/// One row per time and tracked mode: time_s, mode, name, kind, frequency_hz,
/// damping_ratio, real_rad_s, imag_rad_s, growing, gain_margin, gain_margin_frequency_hz,
/// phase_margin_deg, damping_margin (empty when none), mac_with_previous,
/// uncoupled_frequency_hz, uncoupled_damping_ratio (empty before the mode is named).
std::string sweepCsv(const pogo::SweepResult& sweep);

/// What `lvstab pogo --json` writes (without the total time): the result and the lumping.
nlohmann::json vehicleAnalysisJson(const pogo::VehicleAnalysis& analysis);

}  // namespace lvstab::report
