// lvstab flight — the coupled three-axis frozen-time equations (issue 16, flight.coupled).
//
// Coordinates: [pitch plane's coordinates (z, theta, slosh, bending), yaw plane's (y, psi,
// slosh, bending), phi (roll)]. Each plane block is exactly buildEquations() of that plane;
// the couplings are added on top, so with zero couplings the coupled form is the two
// decoupled planes plus a free roll axis (docs/flight.md "Coupled equations").
// Axes: body x forward (roll), the pitch plane's lateral z and the yaw plane's lateral y;
// each plane's angle follows the plane rule (a lateral force f at station x contributes -x f
// to the angle), so the body rotation vector is (phi, theta, -psi).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvstab/flight/equations.h"
#include "lvstab/flight/flight_model.h"

namespace lvstab::flight {

/// Standard gravity, m/s^2: the default `flight.couplings.gravity`.
inline constexpr double kStandardGravityMS2 = 9.80665;

/// The couplings between the planes and the roll channel (frozen values, SI units).
struct CouplingTerms {
  /// Products of inertia about the CG, body axes (I_xy = integral of x y dm, the tensor
  /// being [[I_xx, -I_xy, -I_xz], [-I_xy, I_yy, -I_yz], [-I_xz, -I_yz, I_zz]]), kg m^2.
  double i_xy_kg_m2 = 0, i_xz_kg_m2 = 0, i_yz_kg_m2 = 0;
  /// Lateral CG offset from the vehicle axis (the line of the thrust, the centre of
  /// pressure, the tanks), along body y and z, m.
  double cg_offset_y_m = 0, cg_offset_z_m = 0;
  /// The angle of attack at the centre of pressure includes the local bending slope and
  /// velocity: alpha = theta - sum sigma_i(x_cp) q_i + (zdot + sum phi_i(x_cp) qdot_i)/V - alpha_w.
  bool bending_local_alpha = false;
  /// Gravity of the seed's eqs 71-76 (docs/flight.md "Gravity terms"): theta_0, the angle of
  /// the vehicle axis from the local vertical, a rotation about body +y (the pitch angle's
  /// sense), so the steady gravity in body axes is m g (-cos theta_0, 0, -sin theta_0). The
  /// only term that survives in lvstab's CG-referenced, reference-frame equations is the yaw
  /// translation's -m g sin(theta_0) phi (body +y, the coupled yaw slot). 0 = off.
  double axis_angle_from_vertical_rad = 0;
  double gravity_m_s2 = kStandardGravityMS2;  ///< g
};

/// The roll channel: a rigid roll axis driven by a roll command (differential gimballing or
/// roll thrusters), with aerodynamic roll damping.
struct RollChannel {
  double inertia_kg_m2 = 1;               ///< I_xx about the CG
  double control_moment_n_m_per_rad = 0;  ///< roll moment per rad of roll command
  double aero_damping_n_m_s_per_rad = 0;  ///< roll moment -c phidot
  /// Roll autopilot delta_r,c = -(k_phi phi + k_phi_dot phidot) and its actuator
  /// (second order, no delay, no filter).
  double k_phi = 0, k_phi_dot = 0;
  double actuator_omega_rad_s = 60, actuator_damping = 0.7;
};

enum class Channel { kPitch = 0, kYaw = 1, kRoll = 2 };

struct CoupledEquations {
  std::vector<std::string> coordinates;
  Eigen::MatrixXd mass, damping, stiffness;
  /// Inputs [delta_pitch, delta_yaw, delta_roll]; deltaddot columns for the engine inertia.
  Eigen::MatrixXd b_command, b_command_ddot;
  /// Wind inputs [alpha_w (pitch), beta_w (yaw)].
  Eigen::MatrixXd b_wind;
  int pitch_offset = 0, yaw_offset = 0, roll_index = 0;
  [[nodiscard]] int size() const { return static_cast<int>(coordinates.size()); }
};

/// Assembles the coupled equations from the two frozen planes (physical form), the roll
/// channel and the couplings. Throws ModelInconsistencyError for a coefficient-form plane
/// (no CG-referenced forces to couple) or a non-positive roll inertia.
CoupledEquations buildCoupledEquations(const FrozenPlane& pitch, const FrozenPlane& yaw,
                                       const RollChannel& roll, const CouplingTerms& couplings);

/// The coupled airframe: states [x; xdot], inputs [delta_p, delta_y, delta_r, deltaddot_p,
/// deltaddot_y, deltaddot_r, alpha_w, beta_w]; no outputs (C, D empty). The mass matrix is
/// factorized once.
StateSpace coupledAirframeStateSpace(const CoupledEquations& eq);

/// The multi-loop system broken at one channel's actuator input, the other two loops
/// closed (u = delta_c on them). States: coupled airframe, then per channel (pitch, yaw,
/// roll) actuator (delta, deltadot), delay (Pade order `pade_order` for the broken channel,
/// the plane's `pade_order` for a closed one; roll none), filter (the plane's; roll none). One
/// input u (the broken channel's actuator command), one output delta_c (its autopilot output); L(s)
/// = -delta_c/u, with the broken channel's e^{-s tau} applied outside when pade_order = 0 (as
/// loopStateSpace). The autopilots are the planes' (theta_g, thetadot_r, z_d, zdot_d of each
/// plane's block) and the roll channel's.
StateSpace coupledLoopStateSpace(const FrozenPlane& pitch, const FrozenPlane& yaw,
                                 const RollChannel& roll, const CoupledEquations& eq,
                                 int pade_order, Channel broken);

}  // namespace lvstab::flight
