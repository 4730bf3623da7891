// lvstab — the JSON document of a flight loop analysis, shared by `lvstab flight --json`, the
// flight sweep and the report.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/loop_analysis.h"
#include "lvstab/model/flight_analyses.h"

namespace lvstab::report {

/// {"time_s", "plane", "open_loop_poles", "open_loop_pole_details",
/// "loop_poles_with_actuator_delay_filter", "closed_loop_poles", "closed_loop_pole_details",
/// "closed_loop_stable", "stability": {..., "status"}, "outcome": {"code", "detail",
/// "message", "usable"}, "margins": [{"kind", "frequency_rad_s", "crossing", "gain_db",
/// "phase_deg", "mode"}], rigid/aero/delay margins, "nyquist_distance", "disk_margin",
/// "tail_wags_dog_omega_rad_s", "trim_gimbal_angle_rad", "flexible_modes", "requirements",
/// "state_names"}. SI units (rad/s, s, dB, deg); absent margins are null.
nlohmann::json loopAnalysisJson(const flight::LoopAnalysis& result);

/// The coupled form at one time: {"time_s", "coupled": true, "couplings": {...}, "roll":
/// {...}, "open_loop_poles", "closed_loop_poles", "closed_loop_pole_details",
/// "closed_loop_stable", "loops": {"pitch"|"yaw"|"roll": loopAnalysisJson of the loop broken
/// there with the others closed, "plane" replaced by "loop"}, "outcome"}.
nlohmann::json coupledAnalysisJson(const flight::CoupledAnalysis& result,
                                   const flight::FrozenCoupled& frozen);

/// What `lvstab flight --sweep --json` writes (and FlightSweepResult.to_dict() in Python):
/// {"plane", "all_closed_loop_stable", "eigenvalues_and_nyquist_agree" (every status ok),
/// "sweep": [loopAnalysisJson of each time]}.
nlohmann::json flightSweepJson(flight::Plane plane, const std::vector<flight::LoopAnalysis>& sweep);

/// What `lvstab flight --time T --json` writes: loopAnalysisJson of the analysis with
/// "time_responses": {"<input>": {"theta_peak_rad", "alpha_peak_rad", "delta_peak_rad",
/// "q_alpha_peak_pa_rad", "diverged", "stop_time_s"}} (the inputs simulated; skipped ones are
/// absent) and "time_responses_autopilot": "continuous" (also for a sampled-data autopilot).
nlohmann::json planeAtTimeJson(const model::PlaneAtTime& at);

/// What `lvstab flight --sweep --json` of a coupled model writes: {"coupled": true,
/// "all_closed_loop_stable", "eigenvalues_and_nyquist_agree" (every loop's status ok at every
/// time), "sweep": [coupledAnalysisJson of each time]}.
nlohmann::json coupledSweepJson(const std::vector<model::CoupledAtTime>& sweep);

}  // namespace lvstab::report
