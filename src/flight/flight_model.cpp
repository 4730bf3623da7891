#include "lvstab/flight/flight_model.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::flight {

const char* planeName(Plane plane) { return plane == Plane::kPitch ? "pitch" : "yaw"; }

const ModeStation* BendingModeSpec::find(const std::string& station) const {
  for (const ModeStation& s : at) {
    if (s.station == station) return &s;
  }
  return nullptr;
}

const PlaneModel* FlightModel::find(Plane plane) const {
  for (const PlaneModel& p : planes) {
    if (p.plane == plane) return &p;
  }
  return nullptr;
}

namespace {

void widen(std::optional<std::pair<double, double>>& range, const Scheduled& s) {
  if (!s.isTable()) return;
  const std::pair<double, double> r = s.timeRange();
  if (!range) {
    range = r;
  } else {
    range->first = std::max(range->first, r.first);
    range->second = std::min(range->second, r.second);
  }
}

}  // namespace

std::optional<std::pair<double, double>> PlaneModel::timeRange() const {
  std::optional<std::pair<double, double>> range;
  for (const Scheduled* s : {&mass_kg,
                             &inertia_kg_m2,
                             &cg_station_m,
                             &cg_offset_m,
                             &velocity_m_s,
                             &dynamic_pressure_pa,
                             &normal_force_slope_n_per_rad,
                             &drag_n,
                             &gimballed_thrust_n,
                             &fixed_thrust_n,
                             &gimbal_station_m,
                             &engine_mass_kg,
                             &engine_cg_from_gimbal_m,
                             &engine_inertia_about_gimbal_kg_m2,
                             &coef_mu_c,
                             &coef_a1,
                             &coef_a3,
                             &coef_a4,
                             &actuator_omega_rad_s,
                             &actuator_damping,
                             &actuator_delay_s,
                             &attitude_station_m,
                             &rate_station_m,
                             &drift_station_m,
                             &k_theta,
                             &k_theta_dot,
                             &k_z,
                             &k_z_dot,
                             &gust_amplitude_m_s,
                             &gust_duration_s,
                             &shear_amplitude_m_s,
                             &shear_rise_time_s}) {
    widen(range, *s);
  }
  if (center_of_pressure_station_m) widen(range, *center_of_pressure_station_m);
  if (mu_alpha_per_s2) widen(range, *mu_alpha_per_s2);
  for (const BendingModeSpec& m : bending) {
    widen(range, m.omega_rad_s);
    widen(range, m.damping);
    widen(range, m.generalized_mass_kg);
    for (const ModeStation& st : m.at) {
      widen(range, st.phi);
      widen(range, st.sigma);
    }
  }
  for (const SloshSpec& s : slosh) {
    for (const Scheduled* v : {&s.mass_kg, &s.station_m, &s.omega_rad_s, &s.pendulum_length_m,
                               &s.tank_radius_m, &s.fill_depth_m, &s.damping}) {
      widen(range, *v);
    }
  }
  for (const FilterSection& f : filter) {
    for (const Scheduled* v : {&f.b2, &f.b1, &f.b0, &f.a2, &f.a1, &f.a0}) widen(range, *v);
  }
  return range;
}

double cylindricalTankSloshOmega(double axial_acceleration_m_s2, double radius_m, double depth_m) {
  // First antisymmetric mode of a flat-bottom cylindrical tank, xi_11 = 1.841 (SP-106).
  constexpr double kXi11 = 1.841;
  return std::sqrt(kXi11 * axial_acceleration_m_s2 / radius_m *
                   std::tanh(kXi11 * depth_m / radius_m));
}

double pendulumSloshOmega(double axial_acceleration_m_s2, double length_m) {
  return std::sqrt(axial_acceleration_m_s2 / length_m);
}

double FrozenPlane::axialAcceleration() const {
  if (form == Form::kCoefficients) return -a4;
  return (gimballed_thrust_n + fixed_thrust_n - drag_n) / mass_kg;
}

double FrozenPlane::muAlpha() const {
  if (form == Form::kCoefficients) return mu_alpha;
  return n_alpha_n_per_rad * x_cp_m / inertia_kg_m2;
}

double FrozenPlane::muC() const {
  if (form == Form::kCoefficients) return mu_c;
  return gimballed_thrust_n * l_c_m / inertia_kg_m2;
}

std::optional<double> FrozenPlane::tailWagsDogOmega() const {
  if (form == Form::kCoefficients || (engine_mass_kg <= 0.0 && engine_inertia_kg_m2 <= 0.0)) {
    return std::nullopt;
  }
  const double denominator = engine_inertia_kg_m2 + engine_mass_kg * engine_l_e_m * l_c_m;
  const double numerator = gimballed_thrust_n * l_c_m;
  if (denominator <= 0.0 || numerator <= 0.0) return std::nullopt;
  return std::sqrt(numerator / denominator);
}

std::optional<double> FrozenPlane::tailWagsDogOmegaExact() const {
  if (!tailWagsDogOmega()) return std::nullopt;
  const double denominator = engine_inertia_kg_m2 + engine_mass_kg * engine_l_e_m * l_c_m;
  const double numerator =
      gimballed_thrust_n * l_c_m + engine_mass_kg * engine_l_e_m * axialAcceleration();
  if (numerator <= 0.0) return std::nullopt;
  return std::sqrt(numerator / denominator);
}

double FrozenPlane::trimGimbalAngle() const {
  if (form == Form::kCoefficients || gimballed_thrust_n * l_c_m == 0.0) return 0.0;
  return (gimballed_thrust_n + fixed_thrust_n) * cg_offset_m / (gimballed_thrust_n * l_c_m);
}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& message) {
  throw InputError(fmt::format("{}: {}", path, message));
}

double positiveAt(const Scheduled& s, double t, const char* what) {
  const double v = s.at(t);
  if (!(v > 0.0)) fail(s.path(), fmt::format("{} must be > 0 at t = {} s, found {}", what, t, v));
  return v;
}

/// Rates of the frozen plane (1/s) farther apart than this many decades: ill-conditioned (a
/// physical vehicle spans about 4; a 1e-300 m/s velocity spans 300).
constexpr double kMaxRateDecades = 30.0;

struct Rate {
  double per_s;
  std::string what;
};

/// The characteristic rates of the frozen plane: aerodynamic and thrust rates over velocity,
/// the rigid-body, slosh, bending, actuator and delay frequencies, the autopilot's rates.
std::vector<Rate> characteristicRates(const PlaneModel& m, const FrozenPlane& f) {
  std::vector<Rate> rates;
  const auto add = [&](double r, const std::string& what) {
    if (r != 0.0) rates.push_back({std::abs(r), what});
  };
  const double mu_c = f.muC();
  if (f.form == Form::kPhysical && f.velocity_m_s > 0.0) {
    add(f.n_alpha_n_per_rad / (f.mass_kg * f.velocity_m_s),
        "normal_force_slope / (mass x " + m.velocity_m_s.path() + ")");
    add((f.gimballed_thrust_n + f.fixed_thrust_n) / (f.mass_kg * f.velocity_m_s),
        "thrust / (mass x " + m.velocity_m_s.path() + ")");
  }
  add(std::sqrt(std::abs(f.muAlpha())), "sqrt(|mu_alpha|), the aerodynamic moment rate");
  add(std::sqrt(std::abs(mu_c)), "sqrt(mu_c), the control moment rate");
  for (const FrozenSlosh& sl : f.slosh) add(sl.omega_rad_s, "slosh " + sl.name + " frequency");
  for (const FrozenMode& b : f.bending) add(b.omega_rad_s, "bending " + b.name + " frequency");
  add(f.actuator_omega_rad_s, m.actuator_omega_rad_s.path());
  if (f.actuator_delay_s > 0.0) add(1.0 / f.actuator_delay_s, "1 / " + m.actuator_delay_s.path());
  add(f.k_theta_dot * mu_c, m.k_theta_dot.path() + " x mu_c");
  add(std::sqrt(std::abs(f.k_theta * mu_c)), "sqrt(" + m.k_theta.path() + " x mu_c)");
  return rates;
}

/// Throws InputError "ill-conditioned: the model's scales span N decades" (or a rate that
/// overflows) naming the two extreme rates.
void checkRateSpan(const PlaneModel& m, const FrozenPlane& f) {
  const std::vector<Rate> rates = characteristicRates(m, f);
  const Rate* lo = nullptr;
  const Rate* hi = nullptr;
  for (const Rate& r : rates) {
    if (!std::isfinite(r.per_s)) {
      fail(m.path, fmt::format("ill-conditioned at t = {} s: the rate {} overflows ({}); check "
                               "these values",
                               f.time_s, r.what, r.per_s));
    }
    if (!lo || r.per_s < lo->per_s) lo = &r;
    if (!hi || r.per_s > hi->per_s) hi = &r;
  }
  if (!lo) return;
  const double decades = std::log10(hi->per_s / lo->per_s);
  if (decades > kMaxRateDecades) {
    fail(m.path,
         fmt::format("ill-conditioned at t = {} s: the model's scales span {:.0f} decades "
                     "(rates from {:.3g} 1/s, {}, to {:.3g} 1/s, {}; at most {:.0f} "
                     "decades can be resolved together); check these values",
                     f.time_s, decades, lo->per_s, lo->what, hi->per_s, hi->what, kMaxRateDecades));
  }
}
/// Flight condition: velocity, dynamic pressure, gimballed thrust.
void evaluateFlightCondition(const PlaneModel& m, double t, FrozenPlane& f) {
  f.velocity_m_s = m.velocity_m_s.at(t);
  if (f.velocity_m_s < 0.0) {
    fail(m.velocity_m_s.path(), fmt::format("must be >= 0, found {}", f.velocity_m_s));
  }
  f.dynamic_pressure_pa = m.dynamic_pressure_pa.at(t);
  if (m.engines.empty()) {
    f.gimballed_thrust_n = positiveAt(m.gimballed_thrust_n, t, "gimballed thrust");
  }
}

/// The centre of pressure from the CG: from its station, or from mu_alpha (physical form).
void evaluateCenterOfPressure(const PlaneModel& m, double t, double cg_station, FrozenPlane& f) {
  if (m.center_of_pressure_station_m) {
    f.x_cp_m = m.center_of_pressure_station_m->at(t) - cg_station;
  } else if (m.mu_alpha_per_s2) {
    const double mu = m.mu_alpha_per_s2->at(t);
    if (mu != 0.0 && f.n_alpha_n_per_rad == 0.0) {
      fail(m.mu_alpha_per_s2->path(),
           fmt::format("mu_alpha = {} needs a non-zero normal_force_slope at t = {} s", mu, t));
    }
    f.x_cp_m = f.n_alpha_n_per_rad != 0.0 ? mu * f.inertia_kg_m2 / f.n_alpha_n_per_rad : 0.0;
  }
}

void evaluateEngine(const PlaneModel& m, double t, FrozenPlane& f) {
  f.engine_mass_kg = m.engine_mass_kg.at(t);
  f.engine_l_e_m = m.engine_cg_from_gimbal_m.at(t);
  f.engine_inertia_kg_m2 = m.engine_inertia_about_gimbal_kg_m2.at(t);
  if (f.engine_mass_kg < 0.0 || f.engine_inertia_kg_m2 < 0.0) {
    fail(m.engine_inertia_about_gimbal_kg_m2.path(),
         fmt::format("engine mass and inertia must be >= 0 at t = {} s", t));
  }
}

/// One engine's thrust and mass properties at time t, checked.
struct EngineAt {
  double thrust_n, mass_kg, l_m, inertia_kg_m2;
};
EngineAt engineAt(const EngineSpec& e, double t) {
  const EngineAt a{e.thrust_n.at(t), e.mass_kg.at(t), e.cg_from_gimbal_m.at(t),
                   e.inertia_about_gimbal_kg_m2.at(t)};
  if (a.thrust_n < 0.0) {
    fail(e.thrust_n.path(), fmt::format("must be >= 0 at t = {} s, found {}", t, a.thrust_n));
  }
  if (a.mass_kg < 0.0 || a.inertia_kg_m2 < 0.0) {
    fail(e.path, fmt::format("engine mass and inertia must be >= 0 at t = {} s", t));
  }
  return a;
}

/// `flight.engines`: each command's effect in this plane (the plane's gimbal of every
/// engine, times its deflection per rad of command), the plane's T_c (its own command's
/// force), T_s (the rest of the thrust) and the equivalent engine m_E, l_E, I_E.
void evaluateEngines(const PlaneModel& m, double t, FrozenPlane& f) {
  const bool pitch = m.plane == Plane::kPitch;
  const int own = static_cast<int>(pitch ? Command::kPitch : Command::kYaw);
  f.from_engines = true;
  double total_thrust_n = 0.0;
  double own_mass_kg = 0.0;
  std::optional<double> common_l_m;
  bool same_l = true;
  for (const EngineSpec& e : m.engines) {
    const EngineAt a = engineAt(e, t);
    total_thrust_n += a.thrust_n;
    const std::array<double, kCommandCount>& d = pitch ? e.pitch_deflection : e.yaw_deflection;
    const double arm_m = pitch ? e.y_m : e.z_m;  // roll moment y F_z (pitch), z F_yL (yaw)
    for (int c = 0; c < kCommandCount; ++c) {
      CommandEffect& x = f.command_effects[static_cast<std::size_t>(c)];
      const double dc = d[static_cast<std::size_t>(c)];
      x.force_n += a.thrust_n * dc;
      x.static_moment_kg_m += a.mass_kg * a.l_m * dc;
      x.inertia_kg_m2 += a.inertia_kg_m2 * dc;
      x.roll_moment_n_m += a.thrust_n * arm_m * dc;
      x.roll_static_moment_kg_m2 += a.mass_kg * a.l_m * arm_m * dc;
    }
    const double d_own = d[static_cast<std::size_t>(own)];
    if (d_own != 0.0 && a.mass_kg != 0.0) {
      own_mass_kg += a.mass_kg * d_own;
      same_l = same_l && (!common_l_m || *common_l_m == a.l_m);
      common_l_m = a.l_m;
    }
  }
  const CommandEffect& mine = f.command_effects[static_cast<std::size_t>(own)];
  if (!(mine.force_n > 0.0)) {
    fail(m.path, fmt::format("at t = {} s the {} command deflects no thrust ({} N per rad from "
                             "flight.engines and the mixing): expected > 0",
                             t, planeName(m.plane), mine.force_n));
  }
  f.gimballed_thrust_n = mine.force_n;
  f.fixed_thrust_n = total_thrust_n - mine.force_n;
  f.engine_inertia_kg_m2 = mine.inertia_kg_m2;
  // Only m_E l_E and I_E enter the equations; l_E is the engines' common arm when they share
  // one (so that one engine reproduces its own numbers exactly), else the mass-weighted one.
  f.engine_mass_kg = own_mass_kg;
  if (own_mass_kg > 0.0) {
    f.engine_l_e_m = same_l && common_l_m ? *common_l_m : mine.static_moment_kg_m / own_mass_kg;
  } else if (mine.static_moment_kg_m != 0.0) {
    fail(m.path, fmt::format("at t = {} s the engines deflected by the {} command have masses "
                             "that cancel (sum m_k d_k = {} kg): expected a positive sum",
                             t, planeName(m.plane), own_mass_kg));
  }
}

/// The physical form's mass properties, forces and geometry; returns the CG station (m).
double evaluatePhysicalAirframe(const PlaneModel& m, double t, FrozenPlane& f) {
  f.mass_kg = positiveAt(m.mass_kg, t, "mass");
  f.inertia_kg_m2 = positiveAt(m.inertia_kg_m2, t, "inertia");
  const double cg_station = m.cg_station_m.at(t);
  f.cg_offset_m = m.cg_offset_m.at(t);
  f.n_alpha_n_per_rad = m.normal_force_slope_n_per_rad.at(t);
  f.drag_n = m.drag_n.at(t);
  if (m.engines.empty()) {
    f.fixed_thrust_n = m.fixed_thrust_n.at(t);
  } else {
    evaluateEngines(m, t, f);
  }
  f.l_c_m = cg_station - m.gimbal_station_m.at(t);
  if (!(f.l_c_m > 0.0)) {
    fail(m.gimbal_station_m.path(),
         fmt::format("the gimbal must be aft of the CG at t = {} s: gimbal station {} m, CG "
                     "station {} m",
                     t, m.gimbal_station_m.at(t), cg_station));
  }
  evaluateCenterOfPressure(m, t, cg_station, f);
  if (m.has_engine) evaluateEngine(m, t, f);
  if (f.axialAcceleration() <= 0.0 && !m.slosh.empty()) {
    fail(m.path + ".slosh", fmt::format("slosh needs a positive axial acceleration (F - D)/m, "
                                        "found {} m/s^2 at t = {} s",
                                        f.axialAcceleration(), t));
  }
  return cg_station;
}

void evaluateCoefficients(const PlaneModel& m, double t, FrozenPlane& f) {
  f.mu_alpha = m.mu_alpha_per_s2->at(t);
  f.mu_c = m.coef_mu_c.at(t);
  f.a1 = m.coef_a1.at(t);
  f.a3 = m.coef_a3.at(t);
  f.a4 = m.coef_a4.at(t);
}

/// One slosh mass at time t; `ax` the axial acceleration (m/s^2).
FrozenSlosh frozenSlosh(const SloshSpec& s, double t, double ax, double cg_station) {
  FrozenSlosh fs;
  fs.name = s.name;
  fs.mass_kg = positiveAt(s.mass_kg, t, "slosh mass");
  fs.x_m = s.station_m.at(t) - cg_station;
  fs.damping = s.damping.at(t);
  switch (s.source) {
    case SloshFrequencySource::kFrequency:
      fs.omega_rad_s = positiveAt(s.omega_rad_s, t, "slosh frequency");
      break;
    case SloshFrequencySource::kPendulumLength:
      fs.omega_rad_s = pendulumSloshOmega(ax, positiveAt(s.pendulum_length_m, t, "length"));
      break;
    case SloshFrequencySource::kTank:
      fs.omega_rad_s = cylindricalTankSloshOmega(ax, positiveAt(s.tank_radius_m, t, "radius"),
                                                 positiveAt(s.fill_depth_m, t, "fill depth"));
      break;
  }
  return fs;
}

/// One bending mode at time t: frequency, damping, mass and the mode shape at the stations.
FrozenMode frozenMode(const BendingModeSpec& b, const std::vector<SloshSpec>& slosh, double t) {
  FrozenMode fm;
  fm.name = b.name;
  fm.omega_rad_s = positiveAt(b.omega_rad_s, t, "bending frequency");
  fm.damping = b.damping.at(t);
  fm.generalized_mass_kg = positiveAt(b.generalized_mass_kg, t, "generalized mass");
  auto phi = [&](const std::string& station) {
    const ModeStation* st = b.find(station);
    return st ? st->phi.at(t) : 0.0;
  };
  auto sigma = [&](const std::string& station) {
    const ModeStation* st = b.find(station);
    return st ? st->sigma.at(t) : 0.0;
  };
  fm.phi_gimbal = phi("gimbal");
  fm.sigma_gimbal = sigma("gimbal");
  fm.phi_cp = phi("center_of_pressure");
  fm.sigma_cp = sigma("center_of_pressure");
  fm.sigma_attitude = sigma("attitude");
  fm.sigma_rate = sigma("rate");
  fm.phi_drift = phi("drift");
  for (const SloshSpec& s : slosh) {
    fm.phi_slosh.push_back(phi(s.name));
    fm.sigma_slosh.push_back(sigma(s.name));
  }
  return fm;
}

void evaluateActuator(const PlaneModel& m, double t, FrozenPlane& f) {
  f.actuator_omega_rad_s = positiveAt(m.actuator_omega_rad_s, t, "actuator frequency");
  f.actuator_damping = positiveAt(m.actuator_damping, t, "actuator damping");
  f.actuator_delay_s = m.actuator_delay_s.at(t);
  if (f.actuator_delay_s < 0.0) {
    fail(m.actuator_delay_s.path(), fmt::format("must be >= 0, found {}", f.actuator_delay_s));
  }
  f.pade_order = m.pade_order;
}

/// Sensor stations from the CG and the autopilot gains.
void evaluateSensorsAndGains(const PlaneModel& m, double t, double cg_station, FrozenPlane& f) {
  f.x_attitude_m = m.attitude_station_m.at(t) - cg_station;
  f.x_rate_m = m.rate_station_m.at(t) - cg_station;
  f.x_drift_m = m.drift_station_m.at(t) - cg_station;
  f.k_theta = m.k_theta.at(t);
  f.k_theta_dot = m.k_theta_dot.at(t);
  f.k_z = m.k_z.at(t);
  f.k_z_dot = m.k_z_dot.at(t);
}

/// One filter section at time t; its denominator must be Hurwitz and the section proper.
FrozenPlane::Section frozenSection(const FilterSection& s, double t) {
  FrozenPlane::Section fs{s.b2.at(t), s.b1.at(t), s.b0.at(t), s.a2.at(t), s.a1.at(t), s.a0.at(t)};
  // Hurwitz test of a2 s^2 + a1 s + a0 (or a1 s + a0): every coefficient of one sign.
  const bool second = fs.a2 != 0.0;
  const double sign = second ? (fs.a2 > 0 ? 1.0 : -1.0) : (fs.a1 > 0 ? 1.0 : -1.0);
  // (sign a2 > 0 by the choice of sign; for first order sign a1 > 0 likewise, unless a1 = 0.)
  const bool stable = sign * fs.a1 > 0 && sign * fs.a0 > 0;
  if (!stable) {
    fail(s.path, fmt::format("the section's denominator {} s^2 + {} s + {} has a pole in the "
                             "closed right half-plane or on the imaginary axis at t = {} s "
                             "(expected all coefficients of one sign)",
                             fs.a2, fs.a1, fs.a0, t));
  }
  if (!second && fs.b2 != 0.0) {
    fail(s.path, "a first-order section (a2 = 0) must have b2 = 0 (improper otherwise)");
  }
  return fs;
}

void evaluateWind(const PlaneModel& m, double t, FrozenPlane& f) {
  f.gust_amplitude_m_s = m.gust_amplitude_m_s.at(t);
  f.gust_duration_s = m.gust_duration_s.at(t);
  f.shear_amplitude_m_s = m.shear_amplitude_m_s.at(t);
  f.shear_rise_time_s = m.shear_rise_time_s.at(t);
}
}  // namespace

FrozenPlane evaluate(const PlaneModel& m, double t) {
  FrozenPlane f;
  f.plane = m.plane;
  f.form = m.form;
  f.time_s = t;
  evaluateFlightCondition(m, t, f);
  double cg_station = 0.0;
  if (m.form == Form::kPhysical) {
    cg_station = evaluatePhysicalAirframe(m, t, f);
  } else {
    evaluateCoefficients(m, t, f);
  }
  const double ax = f.axialAcceleration();
  for (const SloshSpec& s : m.slosh) f.slosh.push_back(frozenSlosh(s, t, ax, cg_station));
  f.slosh_bending_coupling = m.slosh_bending_coupling;
  for (const BendingModeSpec& b : m.bending) f.bending.push_back(frozenMode(b, m.slosh, t));
  evaluateActuator(m, t, f);
  evaluateSensorsAndGains(m, t, cg_station, f);
  for (const FilterSection& s : m.filter) f.filter.push_back(frozenSection(s, t));
  f.sample_time_s = m.sample_time_s;
  f.computation_delay_samples = m.computation_delay_samples;
  f.digital_filter = m.digital_filter;
  evaluateWind(m, t, f);
  checkRateSpan(m, f);
  return f;
}

}  // namespace lvstab::flight
