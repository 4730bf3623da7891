// lvstab flight — frozen-time stability analysis of the attitude loop.
//
// Open- and closed-loop eigenvalues (balanced dense eigensolver), the open-loop frequency
// response broken at the actuator input with the exact delay e^{-j omega tau}, every gain
// and phase crossing grouped (aero gain margin, rigid-body phase and gain margins, slosh,
// each bending mode), the delay margin, and a closed-loop stability decision made twice:
// from the closed-loop eigenvalues (Pade delay) and from the Nyquist encirclement count with
// the open-loop unstable poles (exact delay). The two must agree; a disagreement is a status.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lvstab/core/status.h"
#include "lvstab/flight/equations.h"
#include "lvstab/flight/flight_model.h"

namespace lvstab::flight {

struct AnalysisOptions {
  double omega_min_rad_s = 1e-3;
  double omega_max_rad_s = 0;  ///< 0: 20 x the highest model frequency (>= 200 rad/s)
  int points = 3000;           ///< log-spaced points, plus refinement near lightly damped poles
  double gain_margin_required_db = 6.0;
  double phase_margin_required_deg = 30.0;
  double bending_attenuation_required_db = 6.0;
  double bending_phase_required_deg = 30.0;
  /// L(j omega) in modal form (O(n) per frequency, checked against the LU solve, LU when the
  /// eigenvectors are ill-conditioned); false: one LU of (j omega I - A) per frequency.
  bool modal_evaluation = true;
  /// Throws InputError naming the option, expected and found.
  void validate() const;
};

struct Pole {
  std::complex<double> s;
  double omega_rad_s = 0;  ///< |s|
  double damping = 0;      ///< -Re s / |s| (1 for s = 0)
  std::string dominant;    ///< coordinate with the largest participation factor
};

/// Grouping of a crossing. `kDelay`: a phase crossing outside the flexible bands and above the
/// rigid crossover where the delay's own phase lag omega tau exceeds 90 deg (the repeated
/// crossings e^{-j omega tau} brings in at high frequency; see docs/flight.md).
enum class MarginKind { kAeroGain, kRigidPhase, kRigidGain, kSlosh, kBending, kDelay };
const char* marginKindName(MarginKind kind);

/// One crossing of the open-loop frequency response L(j omega).
struct Crossing {
  MarginKind kind = MarginKind::kRigidGain;
  std::string mode;           ///< slosh or bending mode name ("" for rigid / aero)
  bool gain_crossing = true;  ///< |L| = 1 (phase margin) or arg L = 180 deg (gain margin)
  double omega_rad_s = 0;
  double gain_db = 0;    ///< gain margin -20 log10 |L| at a phase crossing; 0 at a gain crossing
  double phase_deg = 0;  ///< phase margin 180 + arg L in (-180, 180] at a gain crossing
};

enum class ModeStabilization { kGainStabilized, kPhaseStabilized, kNotStabilized };
const char* modeStabilizationName(ModeStabilization s);

struct FlexibleModeSummary {
  std::string name;
  bool slosh = false;
  double omega_rad_s = 0;
  double peak_gain_db = 0;  ///< max |L| in the mode's band
  double peak_omega_rad_s = 0;
  double min_phase_distance_deg = 180;  ///< min distance of arg L to -180 where |L| >= -6 dB
  ModeStabilization stabilization = ModeStabilization::kGainStabilized;
};

/// kNyquistIterationLimit: the adaptive phase tracking of the Nyquist count used up its
/// evaluation budget (a badly scaled model); the count is not trusted.
enum class AnalysisStatus {
  kOk,
  kStabilityDisagreement,
  kNyquistUnresolved,
  kNyquistIterationLimit
};
/// "ok", "eigenvalues and Nyquist disagree", ... (the name every module uses: toString).
const char* toString(AnalysisStatus status);
/// The same as toString (kept for existing callers).
const char* analysisStatusName(AnalysisStatus status);

struct Requirement {
  std::string name;
  bool passed = false;
  std::string detail;
};

struct FrequencyPoint {
  double omega_rad_s;
  std::complex<double> L;
};

struct LoopAnalysis {
  double time_s = 0;
  Plane plane = Plane::kPitch;
  std::vector<std::string> state_names;  ///< of the closed loop (Pade delay)
  std::vector<Pole> airframe_poles;      ///< open-loop vehicle poles (rigid, slosh, bending)
  std::vector<Pole> loop_poles;          ///< open loop incl. actuator, delay, filter
  std::vector<Pole> closed_loop_poles;
  /// Sampled-data autopilot (sample_time_s > 0): the loop is the discrete one (docs/flight.md
  /// "Sampled-data autopilot"); loop_poles and closed_loop_poles are then the equivalents ln(z)/T
  /// of the discrete eigenvalues (those at z = 0, the pure-delay registers, left out), and the
  /// discrete closed-loop eigenvalues z themselves are here.
  double sample_time_s = 0;
  std::vector<std::complex<double>> closed_loop_poles_z;
  double closed_loop_spectral_radius = 0;  ///< max |z|; stable when < 1
  int delay_samples = 0;  ///< whole-sample delay q (computation + actuator), the z^-q factor
  /// The closed-loop eigenvalues with the delay as a Pade approximant (q > kMaxDelayRegisters).
  bool closed_loop_delay_as_pade = false;
  int open_loop_unstable = 0;  ///< P, poles with Re > 0 of the open loop
  int closed_loop_unstable_eigen = 0;
  int nyquist_encirclements = 0;  ///< clockwise encirclements of -1 (N); Z = N + P
  int nyquist_unstable = 0;       ///< Z
  bool stable_eigen = false;
  bool stable_nyquist = false;
  bool closed_loop_stable = false;  ///< both agree on stable
  std::vector<Crossing> crossings;
  std::vector<FlexibleModeSummary> flexible_modes;
  std::optional<double> rigid_gain_margin_db, rigid_phase_margin_deg, aero_gain_margin_db;
  std::optional<double> delay_margin_s;
  /// Rigid-body gain margins of the loop k L: the closed loop stays stable for k between
  /// 10^(lower/20) and 10^(upper/20). Lower: the aero_gain / rigid_gain phase crossing with
  /// |L| > 1 closest to 0 dB (negative dB; none for an aerodynamically stable loop); upper: the
  /// one with |L| < 1 closest to 0 dB.
  std::optional<double> rigid_lower_gain_margin_db, rigid_upper_gain_margin_db;
  /// Nyquist distance (python-control's `sm`): min over omega of |1 + L(j omega)|.
  double nyquist_distance = 0;
  double nyquist_distance_omega_rad_s = 0;
  /// Balanced (sigma = 0) disk margin alpha = min 2 |1 + L| / |1 - L| (MATLAB diskmargin): the
  /// loop tolerates simultaneous gain in [(2 - alpha)/(2 + alpha), (2 + alpha)/(2 - alpha)]
  /// and phase +-2 atan(alpha / 2).
  double disk_margin = 0;
  double disk_margin_omega_rad_s = 0;
  /// 20 log10 (2 -+ alpha)/(2 +- alpha); nullopt when alpha >= 2 (unbounded). alpha = 0 when
  /// the closed loop is unstable.
  std::optional<double> disk_gain_margin_low_db, disk_gain_margin_high_db;
  double disk_phase_margin_deg = 0;                       ///< 2 atan(alpha / 2)
  std::optional<double> tail_wags_dog_omega_rad_s;        ///< T_c l_c / (I_E + m_E l_E l_c)
  std::optional<double> tail_wags_dog_exact_omega_rad_s;  ///< with m_E l_E a_x
  double trim_gimbal_angle_rad = 0;
  std::vector<Requirement> requirements;
  std::vector<FrequencyPoint> frequency_response;
  AnalysisStatus status = AnalysisStatus::kOk;
  /// The shared status: a Nyquist count that disagrees with the eigenvalues or could not be
  /// resolved is incomplete, an exhausted phase-tracking budget not converged.
  [[nodiscard]] Status outcome() const;
  [[nodiscard]] std::string briefReport() const;
  [[nodiscard]] std::string fullReport() const;
};

/// L(j omega) of the loop (built with pade_order = 0) times e^{-j omega tau}.
std::complex<double> openLoopResponse(const StateSpace& loop_no_delay, double delay_s,
                                      double omega_rad_s);

/// Whole-sample delay registers kept in the state of the discrete closed loop at most; a
/// longer delay (tau / T + computation delay above this, e.g. T -> 0) is a factor z^-q in
/// the frequency response only, and the closed-loop eigenvalues use the Pade form instead
/// (a sampled-data autopilot), as the continuous analysis does.
inline constexpr int kMaxDelayRegisters = 128;

/// The evaluation budget of the adaptive phase tracking (per Nyquist count).
inline constexpr int kNyquistEvaluationLimit = 400000;

/// What a sweep reuses between frozen times: the log-spaced base frequency grid (rebuilt
/// only when the range or the point count changes). Not thread-safe; one per thread.
class AnalysisWorkspace {
 public:
  /// `points` frequencies log-spaced over [omega_min, omega_max].
  const std::vector<double>& baseGrid(double omega_min_rad_s, double omega_max_rad_s, int points);

 private:
  double omega_min_ = 0, omega_max_ = 0;
  int points_ = 0;
  std::vector<double> grid_;
};

/// Full analysis of one frozen plane.
LoopAnalysis analyze(const FrozenPlane& plane, const AnalysisOptions& options = {});
/// The same, reusing `workspace` between the frozen times of a sweep (identical results).
LoopAnalysis analyze(const FrozenPlane& plane, const AnalysisOptions& options,
                     AnalysisWorkspace& workspace);

}  // namespace lvstab::flight
