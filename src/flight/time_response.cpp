#include "lvstab/flight/time_response.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "lvstab/core/error.h"

// GCC -Wnull-dereference false positive on element writes to fresh Eigen dynamic objects.
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include "lvstab/flight/equations.h"

namespace lvstab::flight {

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
  const Eigen::Index m = cl.B.cols();
  // Exact discretization for inputs held over each step: exp([[A, B], [0, 0]] dt).
  Eigen::MatrixXd aug = Eigen::MatrixXd::Zero(n + m, n + m);
  aug.topLeftCorner(n, n) = cl.A * options.step_s;
  aug.topRightCorner(n, m) = cl.B * options.step_s;
  const Eigen::MatrixXd E = aug.exp();
  const Eigen::MatrixXd Phi = E.topLeftCorner(n, n);
  const Eigen::MatrixXd Gamma = E.topRightCorner(n, m);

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

}  // namespace lvstab::flight
