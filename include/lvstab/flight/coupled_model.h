// lvstab flight — the model-file description of the coupled three-axis form
// (`flight.coupled: true`, docs/flight.md "Coupled equations"): the roll channel and the
// couplings between the planes, every scalar a Scheduled value like the planes'.
#pragma once

#include <optional>
#include <string>
#include <utility>

#include "lvstab/flight/schedule.h"

namespace lvstab::flight {

/// `flight.roll`: the rigid roll axis, its autopilot and actuator.
struct RollModel {
  Scheduled inertia_kg_m2;               ///< I_xx about the CG
  Scheduled aero_damping_n_m_s_per_rad;  ///< roll moment -c phidot
  Scheduled control_moment_n_m_per_rad;  ///< M_r: roll moment per rad of roll command
  Scheduled k_phi, k_phi_dot;            ///< delta_r,c = -(k_phi phi + k_phi_dot phidot)
  Scheduled actuator_omega_rad_s, actuator_damping;
  std::string path;
};

/// `flight.couplings`: products of inertia, lateral CG offset, bending local alpha, gravity.
struct CouplingModel {
  Scheduled i_xy_kg_m2, i_xz_kg_m2, i_yz_kg_m2;
  Scheduled cg_offset_y_m, cg_offset_z_m;
  bool bending_local_alpha = false;
  /// Gravity terms (seed eqs 71-76): theta_0 from the local vertical, deg (0 = off), and g.
  Scheduled axis_angle_from_vertical_deg, gravity_m_s2;
};

struct CoupledModel {
  RollModel roll;
  CouplingModel couplings;
  /// Times covered by every table of the roll channel and the couplings (nullopt: none).
  [[nodiscard]] std::optional<std::pair<double, double>> timeRange() const;
};

}  // namespace lvstab::flight
