// lvstab flight — the frozen-time linear equations and the loop state space.
//
// Generalized coordinates x = [z, theta, xi_1..xi_S (slosh), q_1..q_B (bending)];
//   M xddot + C xdot + K x = b_delta delta + b_deltaddot deltaddot + b_wind alpha_w
// (DESIGN.md section 2; each force and moment is projected on the coordinates by the
// generalized-force rule: a lateral force f at x contributes f to z, -x f to theta and
// phi_i(x) f to q_i; a moment m contributes m to theta and -sigma_i(x) m to q_i — so a
// rigid rotation used as a pseudo-mode, phi = -x, sigma = -1, reproduces the rotation
// equation). Angle of attack alpha = theta + zdot/V - alpha_w (the zdot/V term is dropped at
// V = 0, where it is undefined).
//
// The loop: actuator delta/delta_c = omega_a^2/(s^2 + 2 zeta_a omega_a s + omega_a^2) e^{-s tau}
// (Pade approximation of the plane's order in the state space), sensors theta_g = theta -
// sum sigma_i(x_g) q_i (rate gyro likewise), drift z_d = z - x_d theta + sum phi_i(x_d) q_i,
// autopilot delta_c = H_f(s) [K_theta (theta_c - theta_g) - K_thetadot thetadot_r - K_z z_d -
// K_zdot zdot_d].
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvstab/flight/flight_model.h"

namespace lvstab::flight {

struct SecondOrderEquations {
  std::vector<std::string> coordinates;  ///< "z", "theta", "slosh:<name>", "bending:<name>"
  Eigen::MatrixXd mass, damping, stiffness;
  Eigen::VectorXd b_delta, b_delta_ddot, b_wind;
  /// Output rows over [x; xdot] (size 2n): sensors and angle of attack (alpha also has
  /// alpha_wind_coefficient * alpha_w).
  Eigen::RowVectorXd attitude, rate, drift, drift_rate, alpha;
  double alpha_wind_coefficient = -1.0;
  double dynamic_pressure_pa = 0;
  double velocity_m_s = 0;
  int slosh_count = 0;
  int bending_count = 0;
  [[nodiscard]] int size() const { return static_cast<int>(coordinates.size()); }
};

/// The second-order equations of a frozen plane (physical or coefficient form).
SecondOrderEquations buildEquations(const FrozenPlane& plane);

/// The generalized forces of one command in a frozen plane (physical form), per rad:
/// `b` = the lateral force e.force_n at the gimbal and the engines' moment
/// e.static_moment_kg_m a_x, `b_ddot` = the reaction force e.static_moment_kg_m and moment
/// e.inertia_kg_m2 per rad/s^2 — b_delta and b_delta_ddot of buildEquations for the plane's
/// own command, any command's for the coupled form's multi-engine mixing.
void gimbalCommandColumns(const FrozenPlane& plane, const CommandEffect& e, Eigen::VectorXd& b,
                          Eigen::VectorXd& b_ddot);

/// A linear state space xdot = A x + B u, y = C x + D u with named states, inputs, outputs.
struct StateSpace {
  Eigen::MatrixXd A, B, C, D;
  std::vector<std::string> states, inputs, outputs;
};

/// The airframe alone: states [x; xdot], inputs [delta, deltaddot, alpha_w], outputs
/// [theta_g, thetadot_r, z_d, zdot_d, alpha].
StateSpace airframeStateSpace(const SecondOrderEquations& eq);

/// The loop broken at the actuator input. States: airframe, actuator (delta, deltadot),
/// delay (Pade order `pade_order`; 0 = no delay states), filter. Inputs: [u (actuator
/// command), theta_c, alpha_w]; outputs: [delta_c (autopilot output), theta, alpha, delta,
/// theta_g]. The closed loop is u = delta_c; the open-loop transfer function is
/// L(s) = -delta_c/u (theta_c = alpha_w = 0), with e^{-s tau} applied outside when
/// pade_order = 0.
StateSpace loopStateSpace(const FrozenPlane& plane, const SecondOrderEquations& eq, int pade_order);

/// Closes the loop u = delta_c: inputs [theta_c, alpha_w], outputs as loopStateSpace.
StateSpace closeLoop(const StateSpace& loop);

}  // namespace lvstab::flight
