// lvstab flight — the immutable description of a vehicle's short-period (attitude) model.
//
// One plane (pitch; yaw is the same form with y, psi, beta) of the linearized motion about
// the reference trajectory, after Greensite ch. 1 (seed 002, eqs 45-81) completed as in
// DESIGN.md section 2. Stations are in metres along the vehicle axis, positive FORWARD;
// x = station - cg_station. Two forms of input:
//  * physical: mass, inertia, forces, stations, bending modes with phi and sigma at every
//    station that matters, slosh masses, engine inertia;
//  * coefficients: Greensite's normalized coefficients (mu_alpha, mu_c, a1, a3, a4, bending
//    omega, sigma and phi per unit generalized mass), as in the public Greensite data set.
// Every scalar is a Scheduled value (constant or a table over flight time); evaluate() gives
// the frozen-time values.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "lvstab/flight/coupled_model.h"
#include "lvstab/flight/schedule.h"

namespace lvstab::flight {

enum class Form { kPhysical, kCoefficients };
enum class Plane { kPitch, kYaw };

const char* planeName(Plane plane);

/// Mode deflection phi (m per unit generalized coordinate) and slope sigma = dphi/dx
/// (rad per unit coordinate, x forward) at one station.
struct ModeStation {
  std::string
      station;  ///< "gimbal", "center_of_pressure", "attitude", "rate", "drift" or a slosh name
  Scheduled phi;
  Scheduled sigma;
};

struct BendingModeSpec {
  std::string name;
  Scheduled omega_rad_s;
  Scheduled damping;
  /// Physical form: generalized mass (kg). Coefficient form: 1 (phi at the gimbal is then
  /// given per unit generalized mass, 1/kg).
  Scheduled generalized_mass_kg;
  std::vector<ModeStation> at;
  [[nodiscard]] const ModeStation* find(const std::string& station) const;
};

enum class SloshFrequencySource { kFrequency, kPendulumLength, kTank };

struct SloshSpec {
  std::string name;
  Scheduled mass_kg;
  Scheduled station_m;
  SloshFrequencySource source = SloshFrequencySource::kFrequency;
  Scheduled omega_rad_s;        ///< kFrequency
  Scheduled pendulum_length_m;  ///< kPendulumLength: omega^2 = a_x / L
  Scheduled tank_radius_m;      ///< kTank: omega^2 = 1.841 (a_x/R) tanh(1.841 h/R)
  Scheduled fill_depth_m;
  Scheduled damping;
};

/// One second-order section b(s)/a(s), b = b2 s^2 + b1 s + b0, a = a2 s^2 + a1 s + a0.
struct FilterSection {
  Scheduled b2, b1, b0, a2, a1, a0;
  std::string path;
};

/// One digital filter section in powers of z^-1:
/// H(z) = (b0 + b1 z^-1 + b2 z^-2) / (a0 + a1 z^-1 + a2 z^-2).
struct DigitalSection {
  double b0 = 1, b1 = 0, b2 = 0, a0 = 1, a1 = 0, a2 = 0;
};

/// The commands of the attitude channels, in the order of CommandEffects.
enum class Command { kPitch = 0, kYaw = 1, kRoll = 2 };
constexpr int kCommandCount = 3;

/// One engine of `flight.engines` (multi-engine TVC, docs/flight.md "Engines and TVC
/// mixing"): its thrust, its place in the cross-section (from the vehicle axis, body y right
/// and z down), its gimbal axes and mass properties, and the mixing: its deflections per rad
/// of each command. Every engine is gimballed at the planes' `propulsion.gimbal_station`.
struct EngineSpec {
  std::string name;
  std::string path;  ///< field path of the engine, for messages
  Scheduled thrust_n;
  double y_m = 0, z_m = 0;
  bool gimbal_pitch = false, gimbal_yaw = false;
  Scheduled mass_kg, cg_from_gimbal_m, inertia_about_gimbal_kg_m2;
  /// Pitch-gimbal deflection (thrust component towards body +z) and yaw-gimbal deflection
  /// (towards the yaw plane's lateral axis, body -y) per rad of the [pitch, yaw, roll] command.
  std::array<double, kCommandCount> pitch_deflection{}, yaw_deflection{};
};

struct PlaneModel {
  Plane plane = Plane::kPitch;
  Form form = Form::kPhysical;
  std::string path;  ///< field path of the plane's section, for messages

  // --- physical form -------------------------------------------------------------------
  Scheduled mass_kg, inertia_kg_m2, cg_station_m, cg_offset_m;
  Scheduled velocity_m_s, dynamic_pressure_pa, normal_force_slope_n_per_rad, drag_n;
  std::optional<Scheduled> center_of_pressure_station_m;  ///< or mu_alpha
  std::optional<Scheduled> mu_alpha_per_s2;
  Scheduled gimballed_thrust_n, fixed_thrust_n, gimbal_station_m;
  bool has_engine = false;
  Scheduled engine_mass_kg, engine_cg_from_gimbal_m, engine_inertia_about_gimbal_kg_m2;
  /// `flight.engines` (non-empty: T_c, T_s and the engine terms are computed from them at each
  /// time instead of read from `propulsion`).
  std::vector<EngineSpec> engines;

  // --- coefficient form (Greensite) -------------------------------------------------------
  // zddot = a1 zdot + (a1 V + a4) theta + a3 delta, thetaddot = mu_alpha alpha + mu_c delta
  Scheduled coef_mu_c, coef_a1, coef_a3, coef_a4;  // mu_alpha in mu_alpha_per_s2

  std::vector<BendingModeSpec> bending;
  std::vector<SloshSpec> slosh;
  /// `slosh_bending_coupling` (default true): the slosh masses' share of the bending
  /// kinetic energy (m_j phi_i(x_j) qddot_i in the rigid translation, its rotation and bending
  /// counterparts; docs/flight.md "Slosh masses in the bending motion"). false: the form
  /// before it (the slosh masses coupled to the bending only through their own equation).
  bool slosh_bending_coupling = true;

  // --- actuator, sensors, autopilot, wind --------------------------------------------------
  Scheduled actuator_omega_rad_s, actuator_damping, actuator_delay_s;
  int pade_order = 4;
  Scheduled attitude_station_m, rate_station_m, drift_station_m;
  Scheduled k_theta, k_theta_dot, k_z, k_z_dot;
  std::vector<FilterSection> filter;
  /// Sampled-data autopilot (docs/flight.md "Sampled-data autopilot"): sample time (0 =
  /// continuous), computation delay in whole samples, z-domain sections (the s-domain `filter` is
  /// then Tustin-converted).
  double sample_time_s = 0;
  int computation_delay_samples = 0;
  std::vector<DigitalSection> digital_filter;
  Scheduled gust_amplitude_m_s, gust_duration_s, shear_amplitude_m_s, shear_rise_time_s;

  /// Times covered by every table, or nullopt when the plane has no table.
  [[nodiscard]] std::optional<std::pair<double, double>> timeRange() const;
};

/// The `flight` section: one or two planes.
struct FlightModel {
  std::vector<PlaneModel> planes;
  /// `coupled: true`: the three-axis form (both planes, the roll channel, the couplings).
  std::optional<CoupledModel> coupled;
  [[nodiscard]] const PlaneModel* find(Plane plane) const;
};

// ----------------------------------------------------------------------------------------
// Frozen-time values (everything evaluated at one flight time), x relative to the CG.

struct FrozenMode {
  std::string name;
  double omega_rad_s = 0, damping = 0, generalized_mass_kg = 1;
  double phi_gimbal = 0, sigma_gimbal = 0, phi_cp = 0, sigma_cp = 0;
  double sigma_attitude = 0, sigma_rate = 0, phi_drift = 0;
  std::vector<double> phi_slosh, sigma_slosh;  ///< one per slosh mass
};

struct FrozenSlosh {
  std::string name;
  double mass_kg = 0, x_m = 0, omega_rad_s = 0, damping = 0;
};

/// What one command does in one plane, per rad of command (from the engines' mixing).
struct CommandEffect {
  double force_n = 0;             ///< lateral force at the gimbal (the plane's T_c for its own)
  double static_moment_kg_m = 0;  ///< sum m_k l_k of the deflected engines (reaction force)
  double inertia_kg_m2 = 0;       ///< sum I_k of the deflected engines (reaction moment)
  double roll_moment_n_m = 0;     ///< roll moment of the lateral forces (sum T_k r_k)
  double roll_static_moment_kg_m2 = 0;  ///< roll moment of the reaction forces per deltaddot
};

struct FrozenPlane {
  Plane plane = Plane::kPitch;
  Form form = Form::kPhysical;
  double time_s = 0;
  // rigid body and forces (physical form)
  double mass_kg = 1, inertia_kg_m2 = 1, cg_offset_m = 0;
  double velocity_m_s = 0, dynamic_pressure_pa = 0, n_alpha_n_per_rad = 0, drag_n = 0;
  double x_cp_m = 0;  ///< centre of pressure, forward of the CG (l_alpha)
  double gimballed_thrust_n = 0, fixed_thrust_n = 0;
  double l_c_m = 0;  ///< gimbal aft of the CG: x_T = -l_c
  double engine_mass_kg = 0, engine_l_e_m = 0, engine_inertia_kg_m2 = 0;
  /// From `flight.engines`: every command's effect in this plane (the own command's is
  /// T_c, m_E l_E, I_E above); empty effects without engines.
  bool from_engines = false;
  std::array<CommandEffect, kCommandCount> command_effects{};
  // coefficient form
  double mu_alpha = 0, mu_c = 0, a1 = 0, a3 = 0, a4 = 0;
  std::vector<FrozenMode> bending;
  std::vector<FrozenSlosh> slosh;
  bool slosh_bending_coupling = true;  ///< PlaneModel::slosh_bending_coupling
  // loop
  double actuator_omega_rad_s = 0, actuator_damping = 0, actuator_delay_s = 0;
  int pade_order = 4;
  double x_attitude_m = 0, x_rate_m = 0, x_drift_m = 0;
  double k_theta = 0, k_theta_dot = 0, k_z = 0, k_z_dot = 0;
  struct Section {
    double b2, b1, b0, a2, a1, a0;
  };
  std::vector<Section> filter;
  double sample_time_s = 0;  ///< 0: continuous autopilot
  int computation_delay_samples = 0;
  std::vector<DigitalSection> digital_filter;
  double gust_amplitude_m_s = 0, gust_duration_s = 1, shear_amplitude_m_s = 0,
         shear_rise_time_s = 1;

  /// Axial acceleration a_x = (F - D)/m (physical) or -a4 (coefficients), m/s^2.
  [[nodiscard]] double axialAcceleration() const;
  /// mu_alpha = N_alpha l_alpha / I (physical) or the coefficient, 1/s^2.
  [[nodiscard]] double muAlpha() const;
  /// mu_c = T_c l_c / I, 1/s^2.
  [[nodiscard]] double muC() const;
  /// Tail-wags-dog zero omega_TWD^2 = T_c l_c / (I_E + m_E l_E l_c); nullopt without engine.
  [[nodiscard]] std::optional<double> tailWagsDogOmega() const;
  /// The exact zero of theta/delta without aerodynamics, including the engine-weight moment:
  /// omega^2 = (T_c l_c + m_E l_E a_x) / (I_E + m_E l_E l_c).
  [[nodiscard]] std::optional<double> tailWagsDogOmegaExact() const;
  /// Trim gimbal angle for the lateral CG offset: T_c l_c delta = F cg_offset (rad).
  [[nodiscard]] double trimGimbalAngle() const;
};

/// Evaluates every scalar at `time_s` and checks the frozen values (positive inertia after
/// interpolation, slosh frequencies real, stable filter poles). Throws InputError naming
/// the field path.
FrozenPlane evaluate(const PlaneModel& model, double time_s);

/// First-mode slosh frequency of a cylindrical tank, radius R, liquid depth h, axial
/// acceleration a_x: omega^2 = 1.841 (a_x / R) tanh(1.841 h / R) (NASA SP-106).
double cylindricalTankSloshOmega(double axial_acceleration_m_s2, double radius_m, double depth_m);
/// Pendulum slosh model: omega^2 = a_x / L.
double pendulumSloshOmega(double axial_acceleration_m_s2, double length_m);

}  // namespace lvstab::flight
