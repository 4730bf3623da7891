// lvstab — fitting a matrix-valued function of s sampled over a frequency band, and the
// R(s) = s * (R(s)/s) rebuild of seed 000, section 3.
//
// The POGO solver uses these to approximate the velocity impedance R(s) (seed 000,
// eq. 8) by the form of eq. 13, sum_n C_n/(s - a_n) + D + s E: the seed fits R(s)/s
// (MATLAB's rationalfit has no s E term) and rebuilds
//
//   R(s) = s (sum_n c_n/(s - a_n) + D) = sum_n (a_n c_n)/(s - a_n) + sum_n c_n + s D,
//
// which is exact: residues a_n c_n (conjugate for a conjugate pair), D' = sum_n c_n
// (real, the pairs' imaginary parts cancel) and E' = D (multiplyByS).
//
//   fit::BandSampling band;
//   band.fmin_hz = 1.0;
//   band.fmax_hz = 120.0;
//   fit::OrderSelectionOptions options;
//   options.target_relative_rms_error = 1e-4;
//   fit::FitThroughS r = fit::fitThroughSToTolerance(impedance, band, options);
//   // r.model is R(s) in the eq. 13 form; r.relative_error[k] at r.frequency_hz[k].
#pragma once

#include <functional>
#include <string>

#include "lvstab/core/eigen_types.h"
#include "lvstab/fit/frequency_response.h"
#include "lvstab/fit/order_selection.h"
#include "lvstab/fit/rational_model.h"
#include "lvstab/fit/vector_fit.h"

namespace lvstab::fit {

/// A matrix-valued function of the Laplace variable (rad/s); every call returns the same
/// shape.
using MatrixFunction = std::function<MatrixXcd(Complex s)>;

enum class FrequencySpacing { kLogarithmic, kLinear };

/// Where a function is sampled. Default density: logarithmic, 200 samples per decade
/// (a spacing of 1.16 %, so a resonance of damping ratio zeta, half-power bandwidth
/// 2 zeta f, gets >= 3 samples across it for zeta >= 1.7 %), and at least 200 samples.
/// Increase samples_per_decade for lighter damping. Linear spacing uses min_samples.
struct BandSampling {
  double fmin_hz = 0.0;  ///< > 0 for logarithmic spacing, >= 0 for linear
  double fmax_hz = 0.0;  ///< > fmin_hz
  FrequencySpacing spacing = FrequencySpacing::kLogarithmic;
  int samples_per_decade = 200;  ///< >= 1 (logarithmic)
  int min_samples = 200;         ///< >= 2
  int max_samples = 100000;      ///< >= min_samples

  /// [fmin / (1 + margin), fmax * (1 + margin)]: an analysis band with a margin.
  static BandSampling withMargin(double fmin_hz, double fmax_hz, double margin = 0.25);

  /// Throws InputError naming the field, expected and found.
  void validate() const;
  /// The sample frequencies (Hz), strictly increasing, both ends included.
  [[nodiscard]] VectorXd frequenciesHz() const;
};

/// f(j 2 pi f_k) at band.frequenciesHz(). Throws InputError when the function returns an
/// empty or differently shaped matrix, or a non-finite value (naming the frequency).
FrequencyResponse sampleFunction(const MatrixFunction& f, const BandSampling& band);

/// vectorFit of the sampled function.
VectorFitResult fitFunction(const MatrixFunction& f, const BandSampling& band,
                            const VectorFitOptions& options);
/// selectOrder of the sampled function.
OrderSelectionResult fitFunctionToTolerance(const MatrixFunction& f, const BandSampling& band,
                                            const OrderSelectionOptions& options);

/// R(s) = s H(s) for a model H without E (seed 000, section 3): residues a_n C_n,
/// D' = sum_n C_n (real), E' = D. Exact up to the rounding of a_n C_n and of the sum.
/// Throws InputError when H has a non-zero E (s^2 E is not of the eq. 13 form) or
/// breaks the RationalModel contract.
RationalModel multiplyByS(const RationalModel& h);

/// R(s) fitted through H(s) = R(s)/s.
struct FitThroughS {
  RationalModel model;       ///< R(s) in the eq. 13 form (multiplyByS of the fit of R/s)
  RationalModel over_s;      ///< the fitted H(s) ~ R(s)/s
  VectorFitSummary summary;  ///< of the fit of R(s)/s
  std::string order_reason;  ///< order selection's reason (empty for a fixed order)
  VectorXd frequency_hz;     ///< the sample frequencies
  /// Per sample: ||R_model(s_k) - R(s_k)||_F / ||R(s_k)||_F, evaluated on R directly.
  VectorXd relative_error;
  double relative_rms_error = 0.0;    ///< ||R_model - R||_F / ||R||_F over all samples
  double worst_relative_error = 0.0;  ///< max of relative_error
};

/// Samples R over the band, fits R(s)/s with options (asymptote kNone or kD; kDE is an
/// InputError since s^2 E has no place in eq. 13) and rebuilds R.
FitThroughS fitThroughS(const MatrixFunction& r, const BandSampling& band,
                        const VectorFitOptions& options);
/// As fitThroughS, with the order chosen by selectOrder for options.target_relative_rms_error
/// (the error of R/s, equal per sample to the error of R).
FitThroughS fitThroughSToTolerance(const MatrixFunction& r, const BandSampling& band,
                                   const OrderSelectionOptions& options);

}  // namespace lvstab::fit
