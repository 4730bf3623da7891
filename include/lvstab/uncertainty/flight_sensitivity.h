// lvstab uncertainty — the flight model's closed-loop poles and margins: their values per
// sample of a dispersion and their sensitivities to the parameters of the `flight` section.
//
// Margins (of the frozen plane at one flight time, the loop broken at the actuator input):
//   rigid_gain_margin_db   -20 log10 |L(j w_p)| at the rigid-body phase crossing that gives
//                          flight::LoopAnalysis::rigid_gain_margin_db,
//   rigid_phase_margin_deg 180 + arg L(j w_c) at the crossing giving rigid_phase_margin_deg,
//   bending:<name>_peak_gain_db  the peak of 20 log10 |L(j w)| in the bending mode's band
//                          (a bending margin: the attenuation is its negative);
// each crossing found by the analysis refined on L(j w) itself (secant to rounding in
// log w; the peak by golden section), so that the margins are smooth functions of p.
// Sensitivities: closed-loop poles by eigenvalue perturbation theory,
//   d lambda / dp = y^T A_p x / (y^T x),  x, y right and left eigenvectors of the closed-loop
// A (Pade delay), A_p by a 4-point central difference of A from the model rebuilt at
// p +- h, p +- 2h (h = 1e-4 |p|); margins by the same 4-point central difference of the
// refined margins of the rebuilt model.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/flight/flight_model.h"
#include "lvstab/flight/loop_analysis.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/uncertainty/parameters.h"

namespace lvstab::uncertainty {

/// A named margin of the flight loop (see the header comment); NaN when the loop has none.
struct NamedMargin {
  std::string name;
  double value = 0.0;
};

struct FlightMargins {
  bool closed_loop_stable = false;
  std::vector<NamedMargin> margins;  ///< rigid gain, rigid phase, one peak per bending mode
};

/// The frozen plane of a vehicle at `time_s` ("" plane: the first of the file). InputError
/// without a flight section, for an unknown plane, or for a model with tables over time and
/// no time given (nullopt).
flight::FrozenPlane frozenPlane(const model::Vehicle& vehicle, const std::string& plane,
                                const std::optional<double>& time_s);

/// The margins of a frozen plane from its analysis (the crossings refined on L(j w)).
FlightMargins flightMargins(const flight::FrozenPlane& plane, const flight::LoopAnalysis& analysis);

/// L(j w) of a frozen plane, the loop broken at the actuator input, with the exact delay.
Complex openLoopAt(const flight::FrozenPlane& plane, double omega_rad_s);

struct FlightSensitivityOptions {
  std::optional<double> time_s;  ///< flight time of the frozen plane
  std::string plane;             ///< "pitch", "yaw" or "" (the first)
  double relative_step = 1e-4;   ///< h of the differences, relative to |p|
  void validate() const;
};

struct FlightPoleSensitivity {
  Complex pole;                  ///< closed-loop pole (Im >= 0), of the nominal model
  std::vector<Complex> ds_dp;    ///< per parameter (NaN where the parameter failed)
  std::vector<double> dzeta_dp;  ///< damping ratio -Re s / |s|
};

struct FlightMarginSensitivity {
  std::string name;
  double value = 0.0;
  std::vector<double> d_dp;  ///< per parameter (NaN where the margin is absent nearby)
};

struct FlightSensitivityResult {
  std::vector<std::string> paths;
  std::vector<double> values;
  std::vector<std::string> failures;  ///< per parameter: "" or why it is not differentiable
  double time_s = 0.0;
  bool closed_loop_stable = false;
  std::vector<FlightPoleSensitivity> poles;
  std::vector<FlightMarginSensitivity> margins;
};

/// Every `flight.` parameter that is not an entry of a table over time (those can be named).
std::vector<std::string> flightParameterPaths(const ModelDocument& document);

/// Sensitivities of the closed-loop poles and of the margins. `paths` empty: every
/// flightParameterPaths(). InputError for an unknown path or a model without flight.
FlightSensitivityResult flightSensitivities(const ModelDocument& document,
                                            const std::vector<std::string>& paths,
                                            const FlightSensitivityOptions& options = {});

}  // namespace lvstab::uncertainty
