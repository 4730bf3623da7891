// lvstab flight — closed-loop time responses at one flight time.
//
// The closed loop (Pade delay) is integrated exactly for piecewise-constant inputs sampled
// at the middle of each step (matrix exponential of the augmented system). Inputs: an
// attitude-command step, a (1 - cos) gust and a wind-shear ramp (wind speed w, alpha_w = w/V).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/flight_model.h"
#include "lvstab/io/csv.h"

namespace lvstab::flight {

enum class ResponseInput { kAttitudeStep, kGust, kShear };
const char* responseInputName(ResponseInput input);

struct ResponseOptions {
  double duration_s = 10.0;
  double step_s = 1e-3;
  double attitude_step_rad = 0.01745329251994330;  ///< 1 deg
  /// Throws InputError naming the option, expected and found.
  void validate() const;
};

struct TimeResponse {
  ResponseInput input = ResponseInput::kAttitudeStep;
  std::vector<std::string> columns;  ///< "time_s", "theta_rad", "alpha_rad", "delta_rad", ...
  /// The CSV header of each column (name and SI unit): time [s], theta [rad], ...,
  /// xi_<slosh> [m], q_<mode> [m] (bending coordinate of a dimensionless mode shape).
  std::vector<io::CsvColumn> csv_columns;
  Eigen::MatrixXd samples;  ///< one row per time (up to stop_time_s)
  /// The response diverged: |theta| or |alpha| passed 10 rad (or a value overflowed) at
  /// stop_time_s, where the simulation stopped; the samples end there.
  bool diverged = false;
  double stop_time_s = 0.0;  ///< the last sample's time
  /// Largest |value| of a column.
  [[nodiscard]] double peak(const std::string& column) const;
  /// CSV text (header line `name [unit]`, one row per sample, shortest round-trip numbers).
  [[nodiscard]] std::string csv() const;
};

/// Wind speed (m/s) of the input at time t (0 for the attitude step).
double windSpeed(const FrozenPlane& plane, ResponseInput input, double t_s);

TimeResponse simulate(const FrozenPlane& plane, ResponseInput input,
                      const ResponseOptions& options = {});

/// The axes an attitude step commands in the coupled form (pitch, yaw, roll).
using CommandedAxes = std::array<bool, 3>;

/// The coupled three-axis closed loop (every loop closed, Pade delays, filters), integrated as
/// simulate() integrates a plane's. Inputs: the attitude step of options.attitude_step_rad on
/// each commanded axis (theta_c, psi_c in the planes' own angles, phi_c), or each plane's own
/// gust / shear at once (alpha_w = w_pitch/V, beta_w = w_yaw/V). Columns: time, then per
/// plane the columns of simulate() prefixed `pitch_` / `yaw_` (theta, theta_gyro, alpha, delta,
/// delta_c, q_alpha, z, wind, slosh and bending coordinates; alpha is the plane's own row,
/// without the coupled form's bending-local term), then `roll_phi`, `roll_phi_dot`,
/// `roll_delta`, `roll_delta_c`. With zero couplings each plane's columns are simulate()'s of
/// that plane. Diverged: |theta|, |alpha| of a plane or |phi| above 10 rad.
TimeResponse simulateCoupled(const FrozenCoupled& frozen, ResponseInput input,
                             const ResponseOptions& options = {},
                             const CommandedAxes& commanded = {true, true, true});

}  // namespace lvstab::flight
