#include "lvstab/flight/time_response.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "lvstab/core/error.h"

// GCC -Wnull-dereference false positive on element writes to fresh Eigen dynamic objects.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include "equations_internal.h"
#include "lvstab/flight/coupled_equations.h"
#include "lvstab/flight/equations.h"

namespace lvstab::flight {

namespace {

/// x[k+1] = phi x[k] + gamma u[k]: the exact discretization of x' = A x + B u for inputs held
/// over each step, exp([[A, B], [0, 0]] dt).
struct HeldInputStep {
  Eigen::MatrixXd phi;
  Eigen::MatrixXd gamma;
};

HeldInputStep heldInputStep(const Eigen::Ref<const Eigen::MatrixXd>& A,
                            const Eigen::Ref<const Eigen::MatrixXd>& B, double step_s) {
  const Eigen::Index n = A.rows();
  const Eigen::Index m = B.cols();
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = A * step_s;
  aug.topRightCorner(n, m) = B * step_s;
  const Eigen::MatrixXd E = aug.exp();
  return {E.topLeftCorner(n, n), E.topRightCorner(n, m)};
}

}  // namespace

const char* responseInputName(ResponseInput input) {
  switch (input) {
    case ResponseInput::kAttitudeStep:
      return "attitude_step";
    case ResponseInput::kGust:
      return "gust";
    case ResponseInput::kShear:
      return "shear";
  }
  return "";
}

void ResponseOptions::validate() const {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw InputError(fmt::format("duration: expected > 0 s, found {}", duration_s));
  }
  if (!(step_s > 0.0) || step_s > duration_s) {
    throw InputError(
        fmt::format("step: expected in (0, duration = {}] s, found {}", duration_s, step_s));
  }
  if (duration_s / step_s > 5e6) {
    throw InputError(
        fmt::format("duration/step: expected at most 5e6 steps, found {}", duration_s / step_s));
  }
  if (!std::isfinite(attitude_step_rad)) {
    throw InputError(
        fmt::format("attitude step: expected a finite angle, found {}", attitude_step_rad));
  }
}

double TimeResponse::peak(const std::string& column) const {
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (columns[k] == column)
      return samples.col(static_cast<Eigen::Index>(k)).cwiseAbs().maxCoeff();
  }
  throw InternalError("TimeResponse::peak: no column " + column);
}

std::string TimeResponse::csv() const {
  io::CsvWriter csv(csv_columns);
  for (Eigen::Index i = 0; i < samples.rows(); ++i) {
    for (Eigen::Index k = 0; k < samples.cols(); ++k) csv.number(samples(i, k));
    csv.endRow();
  }
  return csv.str();
}

double windSpeed(const FrozenPlane& plane, ResponseInput input, double t) {
  switch (input) {
    case ResponseInput::kAttitudeStep:
      return 0.0;
    case ResponseInput::kGust: {
      // (1 - cos) gust of peak amplitude A over the duration T.
      const double T = plane.gust_duration_s;
      if (t < 0.0 || t > T) return 0.0;
      return 0.5 * plane.gust_amplitude_m_s * (1.0 - std::cos(2.0 * std::numbers::pi * t / T));
    }
    case ResponseInput::kShear:
      // Linear shear build-up to the amplitude over the rise time, then constant.
      if (t <= 0.0) return 0.0;
      return plane.shear_amplitude_m_s * std::min(1.0, t / plane.shear_rise_time_s);
  }
  return 0.0;
}

/// An attitude or angle of attack beyond this (rad) is a diverged response: the linear
/// small-angle model means nothing there, and the simulation stops.
constexpr double kDivergedAngleRad = 10.0;

TimeResponse simulate(const FrozenPlane& plane, ResponseInput input,
                      const ResponseOptions& options) {
  options.validate();
  if (input != ResponseInput::kAttitudeStep && !(plane.velocity_m_s > 0.0)) {
    throw InputError(
        fmt::format("{} response at t = {} s: the wind angle of attack w/V needs a "
                    "velocity > 0, found {} m/s",
                    responseInputName(input), plane.time_s, plane.velocity_m_s));
  }
  const SecondOrderEquations eq = buildEquations(plane);
  const StateSpace loop = loopStateSpace(plane, eq, plane.pade_order);
  const StateSpace cl = closeLoop(loop);
  const Eigen::Index n = cl.A.rows();
  const HeldInputStep step = heldInputStep(cl.A, cl.B, options.step_s);
  const Eigen::MatrixXd& Phi = step.phi;
  const Eigen::MatrixXd& Gamma = step.gamma;

  TimeResponse r;
  r.input = input;
  r.columns = {"time_s",         "theta_rad", "theta_gyro_rad",
               "alpha_rad",      "delta_rad", "delta_c_rad",
               "q_alpha_pa_rad", "z_m",       "wind_m_s"};
  r.csv_columns = {{"time", "s"},         {"theta", "rad"}, {"theta_gyro", "rad"},
                   {"alpha", "rad"},      {"delta", "rad"}, {"delta_c", "rad"},
                   {"q_alpha", "Pa rad"}, {"z", "m"},       {"wind", "m/s"}};
  const int nc = eq.size();
  for (int k = 2; k < nc; ++k) {
    const std::string& c = eq.coordinates[static_cast<std::size_t>(k)];
    const std::string kind = c.substr(0, c.find(':'));
    const std::string name = (kind == "slosh" ? "xi_" : "q_") + c.substr(c.find(':') + 1);
    r.columns.push_back(name + (kind == "slosh" ? "_m" : ""));
    r.csv_columns.push_back({name, "m"});
  }
  const auto steps = static_cast<Eigen::Index>(std::llround(options.duration_s / options.step_s));
  r.samples = Eigen::MatrixXd::Zero(steps + 1, static_cast<Eigen::Index>(r.columns.size()));
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  const double theta_c = input == ResponseInput::kAttitudeStep ? options.attitude_step_rad : 0.0;
  const double V = plane.velocity_m_s;
  auto inputAt = [&](double t) {
    Eigen::Vector2d u;
    u(0) = theta_c;
    u(1) = V > 0.0 ? windSpeed(plane, input, t) / V : 0.0;
    return u;
  };
  const Eigen::Index delta_index = 2 * static_cast<Eigen::Index>(nc);
  for (Eigen::Index i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) * options.step_s;
    const Eigen::Vector2d u = inputAt(t);
    const Eigen::VectorXd y = cl.C * x + cl.D * u;
    Eigen::RowVectorXd row(r.samples.cols());
    row(0) = t;
    row(1) = x(1);
    row(2) = y(4);
    row(3) = y(2);
    row(4) = x(delta_index);
    row(5) = y(0);
    row(6) = plane.dynamic_pressure_pa * y(2);
    row(7) = x(0);
    row(8) = windSpeed(plane, input, t);
    for (int k = 2; k < nc; ++k) row(7 + k) = x(k);
    r.samples.row(i) = row;
    if (!row.allFinite() || std::abs(row(1)) > kDivergedAngleRad ||
        std::abs(row(3)) > kDivergedAngleRad) {
      // Keep the last finite sample (the first one is always finite: x = 0).
      const Eigen::Index kept = row.allFinite() || i == 0 ? i + 1 : i;
      r.diverged = true;
      r.stop_time_s = r.samples(kept - 1, 0);
      r.samples.conservativeResize(kept, Eigen::NoChange);
      break;
    }
    if (i < steps) {
      const Eigen::Vector2d um = inputAt(t + 0.5 * options.step_s);
      x = Phi * x + Gamma * um;
    }
  }
  if (!r.diverged) r.stop_time_s = static_cast<double>(steps) * options.step_s;
  return r;
}

namespace {

/// One plane's block of the coupled closed loop: its coordinates' offset, its sensor and
/// angle-of-attack rows over the coupled [x; xdot], its actuator state, its delta_c row, and
/// the copy of its filter that carries the attitude command (u_k = F(s) K_theta theta_c on top
/// of the loop's own delta_c: the filter is linear, so this is the command entering the
/// autopilot error).
struct CoupledPlaneBlock {
  const FrozenPlane* plane = nullptr;
  SecondOrderEquations eq;
  int offset = 0;
  Eigen::RowVectorXd attitude, alpha;
  Eigen::Index delta_state = 0;
  Eigen::RowVectorXd delta_c;
  StateSpace command_filter;
  Eigen::Index filter_first = 0;  ///< first state of the command filter copy
};

/// A plane's row over its [x; xdot] embedded in the coupled [x; xdot].
Eigen::RowVectorXd embedPlaneRow(const Eigen::RowVectorXd& row, int plane_size, int offset,
                                 int coupled_size) {
  Eigen::RowVectorXd out = Eigen::RowVectorXd::Zero(2 * static_cast<Eigen::Index>(coupled_size));
  out.segment(offset, plane_size) = row.head(plane_size);
  out.segment(coupled_size + offset, plane_size) = row.tail(plane_size);
  return out;
}

Eigen::Index stateIndex(const StateSpace& s, const std::string& name) {
  for (std::size_t i = 0; i < s.states.size(); ++i) {
    if (s.states[i] == name) return static_cast<Eigen::Index>(i);
  }
  throw InternalError("simulateCoupled: no state " + name);
}

/// The coupled closed loop with inputs [theta_c, psi_c, phi_c, alpha_w, beta_w] and the rows
/// the response columns are read from.
struct CoupledClosedLoop {
  Eigen::MatrixXd A, B;
  std::array<CoupledPlaneBlock, 2> planes;
  Eigen::Index phi = 0, phi_dot = 0, roll_delta = 0;
  Eigen::RowVectorXd roll_delta_c;
  double k_phi = 0;
};

CoupledClosedLoop coupledClosedLoop(const FrozenCoupled& f) {
  const CoupledEquations eq = buildCoupledEquations(f.pitch, f.yaw, f.roll, f.couplings);
  const int n = eq.size();
  const StateSpace air = coupledAirframeStateSpace(eq);
  std::array<StateSpace, 3> loops;
  loops[0] = coupledLoopStateSpace(f.pitch, f.yaw, f.roll, eq, f.pitch.pade_order, Channel::kPitch);
  loops[1] = coupledLoopStateSpace(f.pitch, f.yaw, f.roll, eq, f.yaw.pade_order, Channel::kYaw);
  loops[2] = coupledLoopStateSpace(f.pitch, f.yaw, f.roll, eq, 0, Channel::kRoll);
  CoupledClosedLoop c;
  const Eigen::Index N = loops[0].A.rows();
  const std::array<const FrozenPlane*, 2> planes{&f.pitch, &f.yaw};
  const std::array<int, 2> offsets{eq.pitch_offset, eq.yaw_offset};
  const std::array<const char*, 2> names{"pitch", "yaw"};
  Eigen::Index total = N;
  for (std::size_t k = 0; k < 2; ++k) {
    CoupledPlaneBlock& b = c.planes[k];
    b.plane = planes[k];
    b.eq = buildEquations(*planes[k]);
    b.offset = offsets[k];
    b.attitude = embedPlaneRow(b.eq.attitude, b.eq.size(), b.offset, n);
    b.alpha = embedPlaneRow(b.eq.alpha, b.eq.size(), b.offset, n);
    b.delta_state = stateIndex(loops[k], std::string(names[k]) + ":controller0");
    b.delta_c = loops[k].C.row(0);
    b.command_filter = filterStateSpace(planes[k]->filter);
    b.filter_first = total;
    total += b.command_filter.A.rows();
  }
  c.A = Eigen::MatrixXd::Zero(total, total);
  c.B = Eigen::MatrixXd::Zero(total, 5);
  c.A.topLeftCorner(N, N) = loops[0].A + loops[0].B * loops[0].C;
  for (std::size_t k = 0; k < 2; ++k) {
    const CoupledPlaneBlock& b = c.planes[k];
    const StateSpace& F = b.command_filter;
    const Eigen::Index nf = F.A.rows();
    const double gain = b.plane->k_theta;
    const auto col = static_cast<Eigen::Index>(k);
    if (nf > 0) {
      c.A.block(b.filter_first, b.filter_first, nf, nf) = F.A;
      c.A.block(0, b.filter_first, N, nf) = loops[k].B * F.C;
      c.B.block(b.filter_first, col, nf, 1) = F.B * gain;
    }
    c.B.block(0, col, N, 1) = loops[k].B * (F.D(0, 0) * gain);
  }
  c.k_phi = f.roll.k_phi;
  c.B.block(0, 2, N, 1) = loops[2].B * c.k_phi;
  c.B.block(0, 3, air.A.rows(), 2) = air.B.middleCols(6, 2);
  c.phi = eq.roll_index;
  c.phi_dot = n + eq.roll_index;
  c.roll_delta = stateIndex(loops[2], "roll:controller0");
  c.roll_delta_c = loops[2].C.row(0);
  return c;
}

/// The columns of the coupled response: time, each plane's (prefixed), roll's.
void coupledColumns(TimeResponse& r, const CoupledClosedLoop& c) {
  r.columns = {"time_s"};
  r.csv_columns = {{"time", "s"}};
  for (std::size_t k = 0; k < 2; ++k) {
    const std::string p = k == 0 ? "pitch_" : "yaw_";
    const std::array<std::pair<const char*, const char*>, 8> plane_cols{{{"theta", "rad"},
                                                                         {"theta_gyro", "rad"},
                                                                         {"alpha", "rad"},
                                                                         {"delta", "rad"},
                                                                         {"delta_c", "rad"},
                                                                         {"q_alpha", "Pa rad"},
                                                                         {"z", "m"},
                                                                         {"wind", "m/s"}}};
    const std::array<const char*, 8> suffix{"_rad", "_rad",    "_rad", "_rad",
                                            "_rad", "_pa_rad", "_m",   "_m_s"};
    for (std::size_t i = 0; i < plane_cols.size(); ++i) {
      r.columns.push_back(p + plane_cols[i].first + suffix[i]);
      r.csv_columns.push_back({p + plane_cols[i].first, plane_cols[i].second});
    }
    const SecondOrderEquations& e = c.planes[k].eq;
    for (int j = 2; j < e.size(); ++j) {
      const std::string& name = e.coordinates[static_cast<std::size_t>(j)];
      const std::string kind = name.substr(0, name.find(':'));
      const std::string col =
          p + (kind == "slosh" ? "xi_" : "q_") + name.substr(name.find(':') + 1);
      r.columns.push_back(col + (kind == "slosh" ? "_m" : ""));
      r.csv_columns.push_back({col, "m"});
    }
  }
  for (const char* name : {"roll_phi", "roll_phi_dot", "roll_delta", "roll_delta_c"}) {
    r.columns.emplace_back(std::string(name) +
                           (std::string(name) == "roll_phi_dot" ? "_rad_s" : "_rad"));
    r.csv_columns.push_back({name, std::string(name) == "roll_phi_dot" ? "rad/s" : "rad"});
  }
}

/// Inputs [theta_c, psi_c, phi_c, alpha_w, beta_w] at time t.
Eigen::VectorXd coupledInput(const FrozenCoupled& f, ResponseInput input, double t,
                             const ResponseOptions& options, const CommandedAxes& commanded) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(5);
  if (input == ResponseInput::kAttitudeStep) {
    for (Eigen::Index k = 0; k < 3; ++k) {
      u(k) = commanded[static_cast<std::size_t>(k)] ? options.attitude_step_rad : 0.0;
    }
    return u;
  }
  u(3) = windSpeed(f.pitch, input, t) / f.pitch.velocity_m_s;
  u(4) = windSpeed(f.yaw, input, t) / f.yaw.velocity_m_s;
  return u;
}

/// One sample row of the coupled response.
Eigen::RowVectorXd coupledRow(const CoupledClosedLoop& c, ResponseInput input, double t,
                              const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                              Eigen::Index columns) {
  Eigen::RowVectorXd row(columns);
  Eigen::Index j = 0;
  row(j++) = t;
  const Eigen::Index na = c.planes[0].attitude.size();
  for (std::size_t k = 0; k < 2; ++k) {
    const CoupledPlaneBlock& b = c.planes[k];
    const StateSpace& F = b.command_filter;
    const double command = u(static_cast<Eigen::Index>(k));
    double delta_c =
        (b.delta_c * x.head(b.delta_c.size()))(0) + F.D(0, 0) * b.plane->k_theta * command;
    if (F.A.rows() > 0) delta_c += (F.C * x.segment(b.filter_first, F.A.rows()))(0);
    const double alpha = (b.alpha * x.head(na))(0) +
                         b.eq.alpha_wind_coefficient * u(3 + static_cast<Eigen::Index>(k));
    row(j++) = x(b.offset + 1);
    row(j++) = (b.attitude * x.head(na))(0);
    row(j++) = alpha;
    row(j++) = x(b.delta_state);
    row(j++) = delta_c;
    row(j++) = b.plane->dynamic_pressure_pa * alpha;
    row(j++) = x(b.offset);
    row(j++) = windSpeed(*b.plane, input, t);
    for (int i = 2; i < b.eq.size(); ++i) row(j++) = x(b.offset + i);
  }
  row(j++) = x(c.phi);
  row(j++) = x(c.phi_dot);
  row(j++) = x(c.roll_delta);
  row(j++) = (c.roll_delta_c * x.head(c.roll_delta_c.size()))(0) + c.k_phi * u(2);
  return row;
}

/// The columns whose magnitude above kDivergedAngleRad ends the coupled simulation.
std::vector<Eigen::Index> divergenceColumns(const TimeResponse& r) {
  std::vector<Eigen::Index> out;
  for (std::size_t k = 0; k < r.columns.size(); ++k) {
    const std::string& name = r.columns[k];
    if (name == "pitch_theta_rad" || name == "pitch_alpha_rad" || name == "yaw_theta_rad" ||
        name == "yaw_alpha_rad" || name == "roll_phi_rad") {
      out.push_back(static_cast<Eigen::Index>(k));
    }
  }
  return out;
}

bool coupledDiverged(const std::vector<Eigen::Index>& angles, const Eigen::RowVectorXd& row) {
  if (!row.allFinite()) return true;
  return std::any_of(angles.begin(), angles.end(),
                     [&](Eigen::Index k) { return std::abs(row(k)) > kDivergedAngleRad; });
}

}  // namespace

TimeResponse simulateCoupled(const FrozenCoupled& frozen, ResponseInput input,
                             const ResponseOptions& options, const CommandedAxes& commanded) {
  options.validate();
  if (input != ResponseInput::kAttitudeStep &&
      !(frozen.pitch.velocity_m_s > 0.0 && frozen.yaw.velocity_m_s > 0.0)) {
    throw InputError(
        fmt::format("{} response at t = {} s (coupled form): the wind angles w/V need a velocity "
                    "> 0 in both planes, found {} and {} m/s",
                    responseInputName(input), frozen.time_s, frozen.pitch.velocity_m_s,
                    frozen.yaw.velocity_m_s));
  }
  const CoupledClosedLoop c = coupledClosedLoop(frozen);
  const Eigen::Index n = c.A.rows();
  const HeldInputStep step = heldInputStep(c.A, c.B, options.step_s);
  const Eigen::MatrixXd& Phi = step.phi;
  const Eigen::MatrixXd& Gamma = step.gamma;

  TimeResponse r;
  r.input = input;
  coupledColumns(r, c);
  const auto steps = static_cast<Eigen::Index>(std::llround(options.duration_s / options.step_s));
  const auto cols = static_cast<Eigen::Index>(r.columns.size());
  r.samples = Eigen::MatrixXd::Zero(steps + 1, cols);
  const std::vector<Eigen::Index> angles = divergenceColumns(r);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (Eigen::Index i = 0; i <= steps; ++i) {
    const double t = static_cast<double>(i) * options.step_s;
    const Eigen::VectorXd u = coupledInput(frozen, input, t, options, commanded);
    const Eigen::RowVectorXd row = coupledRow(c, input, t, x, u, cols);
    r.samples.row(i) = row;
    if (coupledDiverged(angles, row)) {
      const Eigen::Index kept = row.allFinite() || i == 0 ? i + 1 : i;
      r.diverged = true;
      r.stop_time_s = r.samples(kept - 1, 0);
      r.samples.conservativeResize(kept, Eigen::NoChange);
      break;
    }
    if (i < steps) {
      const Eigen::VectorXd um =
          coupledInput(frozen, input, t + 0.5 * options.step_s, options, commanded);
      x = Phi * x + Gamma * um;
    }
  }
  if (!r.diverged) r.stop_time_s = static_cast<double>(steps) * options.step_s;
  return r;
}

}  // namespace lvstab::flight
