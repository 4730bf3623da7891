// lvstab flight — closed-loop time responses at one flight time.
//
// The closed loop (Pade delay) is integrated exactly for piecewise-constant inputs sampled
// at the middle of each step (matrix exponential of the augmented system). Inputs: an
// attitude-command step, a (1 - cos) gust and a wind-shear ramp (wind speed w, alpha_w = w/V).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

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

}  // namespace lvstab::flight
