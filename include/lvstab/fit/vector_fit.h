// lvstab — relaxed vector fitting of a matrix-valued frequency response with common poles.
//
// Fits  H(s) ~ sum_n C_n / (s - a_n) + D + s E   (seed 000, eq. 13)  to samples H(s_k),
// s_k = j omega_k, with the poles a_n common to every matrix entry.
//
// Algorithm (docs/fit.md has the derivation):
//  * Relaxed vector fitting (Gustavsen, IEEE Trans. Power Delivery 21(3), 2006): each
//    iteration solves the linear least-squares problem
//        sigma(s) H(s) ~ sum_n C_n phi_n(s) + D + s E,   sigma(s) = sum_n c~_n phi_n(s) + d~
//    with the non-triviality constraint Re sum_k sigma(s_k) = K, and relocates the poles
//    to the zeros of sigma (eigenvalues of A - b c~^T / d~). Unstable poles are flipped
//    into the left half plane. When |d~| < 1e-8 the step is redone with d~ fixed
//    (Gustavsen's safeguard).
//  * The fast formulation (Deschrijver et al., IEEE MWCL 18(6), 2008): the residues of
//    each entry are eliminated by a QR factorization of that entry's block; only the small
//    R22 blocks of the sigma unknowns are stacked for the pole identification. When every
//    entry has the same weights the basis [phi, 1, s] is factorized once per iteration.
//  * Real arithmetic: a conjugate pair a, conj(a) uses the real basis
//    1/(s-a) + 1/(s-conj a) and j/(s-a) - j/(s-conj a), so the residues of a pair are
//    exact conjugates and H(conj s) = conj H(s) holds exactly.
//  * Frequency normalization: s and the poles are divided by the mean of omega_k.
//  * Convergence: the relative change of the poles between iterations (pole_tolerance),
//    or the stagnation of the fit error (error_change_tolerance); capped by
//    max_iterations. The residues of the final poles are identified in a last
//    least-squares solve, and the error is measured by evaluating the final model.
//
// Example:
//   fit::FrequencyResponse data = fit::FrequencyResponse::fromHz(f_hz, h, 4, 2);
//   fit::VectorFitOptions options;
//   options.order = 8;
//   options.asymptote = fit::Asymptote::kD;
//   fit::VectorFitResult result = fit::vectorFit(data, options);
//   std::cout << result.summary.briefReport() << "\n";
//   if (result.summary.status != fit::VectorFitStatus::kConverged) { ... }
//   MatrixXcd h_fit = result.model.evaluate(Complex(0.0, 2.0 * M_PI * 10.0));
#pragma once

#include <string>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/core/status.h"
#include "lvstab/fit/frequency_response.h"
#include "lvstab/fit/rational_model.h"

namespace lvstab::fit {

/// Which polynomial terms the model has besides the partial fractions.
enum class Asymptote {
  kNone,  ///< strictly proper: D = E = 0
  kD,     ///< D fitted, E = 0
  kDE,    ///< D and E fitted (D + s E)
};

/// Weights of the least-squares problem, per sample and matrix entry.
enum class Weighting {
  kNone,              ///< every sample counts the same (absolute error)
  kInverseMagnitude,  ///< w = 1 / |H_e(s_k)| (relative error per entry)
  kUser,              ///< VectorFitOptions::user_weights
};

/// Spacing of the default initial poles over [omega_min, omega_max] of the data.
enum class InitialPoleSpacing {
  kAuto,         ///< logarithmic when omega_max / omega_min >= 1000, linear otherwise
  kLinear,       ///< linearly spaced imaginary parts
  kLogarithmic,  ///< logarithmically spaced imaginary parts
};

/// The error a target applies to (VectorFitOptions, OrderSelectionOptions).
enum class ErrorMeasure {
  kRelativeRms,            ///< ||H_fit - H||_F / ||H||_F over all samples and entries
  kWorstEntryRelativeRms,  ///< max over entries of ||h_fit,e - h_e|| / ||h_e||
};

struct VectorFitOptions {
  /// Number of poles N (a conjugate pair counts two). >= 1.
  int order = 6;
  Asymptote asymptote = Asymptote::kD;
  Weighting weighting = Weighting::kNone;
  /// With Weighting::kUser: K x 1 (one weight per sample, every entry) or K x (rows*cols),
  /// positive and finite.
  MatrixXd user_weights;
  /// Initial poles (rad/s). Empty: Gustavsen's recipe, order/2 pairs
  /// a = -beta/100 +/- j beta with beta spaced over the data band (plus one real pole
  /// -beta_mid for an odd order). Otherwise exactly `order` poles in the RationalModel
  /// layout (pairs consecutive, Im > 0 first, exact conjugates), finite, none at 0.
  VectorXcd initial_poles;
  InitialPoleSpacing initial_pole_spacing = InitialPoleSpacing::kAuto;
  /// Damping of the recipe's initial pairs, Re(a) = -initial_damping * Im(a). In (0, 1).
  double initial_damping = 0.01;
  /// Relaxed vector fitting (Gustavsen 2006). false: the original formulation with
  /// sigma's constant fixed to 1 (Gustavsen and Semlyen 1999).
  bool relaxed = true;
  /// Flip poles with Re(a) > 0 to -Re(a) after each relocation.
  bool enforce_stable_poles = true;
  /// Iteration cap (pole relocations). >= 1.
  int max_iterations = 50;
  /// Converged when max_n |a_n(new) - a_n(old)| / |a_n(old)| <= pole_tolerance
  /// (poles matched to their nearest neighbour). In (0, 1).
  double pole_tolerance = 1e-10;
  /// Also converged when the relative RMS fit error of two successive iterations differs
  /// by at most error_change_tolerance times the error plus 64 eps (the fit stopped
  /// improving, as for noisy data, too low an order, or an exact fit whose surplus poles
  /// wander). In (0, 1).
  double error_change_tolerance = 1e-6;
  /// Optional goal for the relative RMS error (0 = none). When set, the iteration also
  /// stops (converged) once the error of two successive pole sets is below it; when the
  /// converged fit does not reach it, the status is kToleranceNotReached. >= 0.
  double target_relative_rms_error = 0.0;
  /// What target_relative_rms_error applies to (errors weighted as fitted).
  ErrorMeasure target_measure = ErrorMeasure::kRelativeRms;
  /// Above this condition number of the (column-scaled) residue least-squares problem the
  /// message warns; the status is kIllConditioned only when the conditioning actually costs
  /// accuracy (max_accuracy_loss). > 1.
  double max_condition_number = 1e13;
  /// Status kIllConditioned when the error of the reported model (evaluated with the reported
  /// residues, weighted as fitted) exceeds this many times the error the residue
  /// least-squares solve claims (floored at rounding level, 1000 eps). > 1.
  double max_accuracy_loss = 10.0;

  /// Throws InputError naming the option, the expected range and the value found.
  void validate() const;
};

/// The overall verdict on a fit: is the model usable, and does it meet the target?
enum class VectorFitStatus {
  kConverged,            ///< usable: poles or error settled (and the target, if any, reached)
  kMaxIterations,        ///< not usable: the error was still improving at max_iterations
  kIllConditioned,       ///< not usable: the reported residues lose accuracy (or not finite)
  kToleranceNotReached,  ///< usable, but the error is above target_relative_rms_error
};

/// "converged", "max iterations", "ill-conditioned", "tolerance not reached".
std::string toString(VectorFitStatus status);

/// How the pole iteration ended (separate from the accuracy of the model).
enum class IterationOutcome {
  kPolesSettled,      ///< the poles moved by at most pole_tolerance
  kErrorSettled,      ///< the error stopped changing (error_change_tolerance), or it no
                      ///< longer improved over the last iterations before max_iterations
                      ///< while surplus poles kept moving
  kTargetMet,         ///< two successive pole sets met target_relative_rms_error
  kMaxIterations,     ///< max_iterations reached with the error still improving
  kRelocationFailed,  ///< the pole relocation gave non-finite poles
  kPolesGiven,        ///< no relocation (fitResidues): the residues of the given poles
};

/// "poles settled", "error settled", "target met", "max iterations", "relocation failed",
/// "poles given".
std::string toString(IterationOutcome outcome);

/// One pole relocation.
struct VectorFitIteration {
  double relative_rms_error = 0.0;    ///< (weighted) fit error with the poles before the step
  double pole_change = 0.0;           ///< relative change of the poles in this step
  double sigma_constant = 0.0;        ///< d~ of sigma (normalized); 1 when not relaxed
  bool sigma_constant_fixed = false;  ///< the |d~| < 1e-8 safeguard was used
  double condition_number = 0.0;      ///< of the stacked (column-scaled) R22 problem
};

struct VectorFitSummary {
  /// The verdict (usable? target met?); iteration and accuracy below say why.
  VectorFitStatus status = VectorFitStatus::kMaxIterations;
  std::string message;  ///< why it stopped, in words
  /// How the iteration ended.
  IterationOutcome iteration = IterationOutcome::kMaxIterations;
  /// A target was set (VectorFitOptions::target_relative_rms_error > 0) and is met by the
  /// reported model (on target_measure). false when no target was set.
  bool target_set = false;
  bool target_met = false;
  /// The weighted relative RMS error the final residue least-squares solve claims, and that
  /// of the reported model evaluated with the reported residues (same weights). Their ratio
  /// is the accuracy the conditioning cost.
  double claimed_relative_error = 0.0;
  double evaluated_relative_error = 0.0;
  int iterations = 0;  ///< pole relocations performed
  int order = 0;
  Eigen::Index sample_count = 0;
  Eigen::Index entry_count = 0;
  /// sqrt(sum_{k,e} |H_fit - H|^2 / (K * entries)), in the units of H (unweighted).
  double rms_error = 0.0;
  /// ||H_fit - H||_F / ||H||_F over all samples and entries.
  double relative_rms_error = 0.0;
  /// max_k of sample_relative_error.
  double worst_relative_error = 0.0;
  /// Per entry e: ||h_fit,e - h_e|| / ||h_e|| (over the samples; ||H||_F / sqrt(entries)
  /// replaces ||h_e|| for an entry that is identically zero).
  VectorXd entry_relative_rms_error;
  /// Per sample k: ||H_fit(s_k) - H(s_k)||_F / ||H(s_k)||_F (RMS of ||H(s_k)||_F replaces a
  /// zero denominator).
  VectorXd sample_relative_error;
  /// Condition number of the column-scaled residue least-squares problem of the final
  /// poles (worst entry when the weights differ per entry), and of the last stacked
  /// pole-identification problem.
  double residue_condition_number = 0.0;
  double pole_condition_number = 0.0;
  double final_pole_change = 0.0;
  /// Normalization: s / omega_scale with omega_scale = mean omega_k (rad/s).
  double omega_scale_rad_s = 1.0;
  std::vector<VectorFitIteration> history;

  [[nodiscard]] bool converged() const { return status == VectorFitStatus::kConverged; }
  /// The model can be used as reported (kConverged or kToleranceNotReached): its error is
  /// what the summary says.
  [[nodiscard]] bool usable() const {
    return status == VectorFitStatus::kConverged || status == VectorFitStatus::kToleranceNotReached;
  }
  /// The shared status: kToleranceNotReached is usable but "target not met".
  [[nodiscard]] Status outcome() const;
  /// One line: status, order, iterations, errors.
  [[nodiscard]] std::string briefReport() const;
  /// Several lines: the brief report, the message, conditioning, per-entry errors and the
  /// iteration history.
  [[nodiscard]] std::string fullReport() const;
};

struct VectorFitResult {
  RationalModel model;
  VectorFitSummary summary;
  [[nodiscard]] Status outcome() const { return summary.outcome(); }
  [[nodiscard]] std::string briefReport() const { return summary.briefReport(); }
  [[nodiscard]] std::string fullReport() const { return summary.fullReport(); }
};

/// Fits `data` with options.order common poles. Validates data and options first
/// (InputError), including the sample count: each entry's least-squares block
/// [basis | sigma terms | data] has 2K real rows for 2N + 2 + (0, 1 or 2 asymptote terms)
/// columns, so K >= minimumSampleCount(N, asymptote) samples are required; a response
/// that is zero everywhere is also an InputError. Numerical outcomes (no convergence,
/// ill-conditioning, target missed) are statuses, never exceptions.
VectorFitResult vectorFit(const FrequencyResponse& data, const VectorFitOptions& options);

/// The residues (and D, E) of the poles options.initial_poles, without relocating them: one
/// least-squares solve, with the statuses and errors of vectorFit (iteration kPolesGiven).
/// Throws InputError as vectorFit, and when no initial poles are given.
VectorFitResult fitResidues(const FrequencyResponse& data, const VectorFitOptions& options);

/// The fitted model evaluated at every sample: K x (rows * cols), same layout as
/// FrequencyResponse::samples.
MatrixXcd evaluateAtSamples(const RationalModel& model, const Eigen::Ref<const VectorXcd>& s);

/// Minimum number of frequency samples vectorFit needs for `order` poles.
Eigen::Index minimumSampleCount(int order, Asymptote asymptote);

/// Gustavsen's initial poles (rad/s) for the band [omega_min, omega_max]: order/2 pairs
/// -damping*beta +/- j beta, beta spaced linearly or logarithmically (kAuto: log when
/// omega_max/omega_min >= 1000); an odd order adds the real pole -beta_mid (the middle
/// of the band, arithmetic or geometric). omega_min may be 0 (then the lowest beta is
/// omega_max / 1000 for logarithmic spacing).
VectorXcd initialPoles(int order, double omega_min_rad_s, double omega_max_rad_s,
                       InitialPoleSpacing spacing, double damping = 0.01);

}  // namespace lvstab::fit
