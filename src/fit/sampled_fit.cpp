#include "lvstab/fit/sampled_fit.h"

#include <cmath>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"

namespace lvstab::fit {

BandSampling BandSampling::withMargin(double fmin_hz, double fmax_hz, double margin) {
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    throw InputError(
        fmt::format("BandSampling::withMargin: expected margin >= 0, found {}", margin));
  }
  BandSampling band;
  band.fmin_hz = fmin_hz / (1.0 + margin);
  band.fmax_hz = fmax_hz * (1.0 + margin);
  band.validate();
  return band;
}

void BandSampling::validate() const {
  const auto fail = [](const std::string& what) { throw InputError("BandSampling." + what); };
  const bool log = spacing == FrequencySpacing::kLogarithmic;
  if (!std::isfinite(fmin_hz) || (log ? !(fmin_hz > 0.0) : !(fmin_hz >= 0.0))) {
    fail(fmt::format("fmin_hz: expected a finite frequency {} 0, found {}",
                     log ? ">" : ">=", fmin_hz));
  }
  if (!std::isfinite(fmax_hz) || !(fmax_hz > fmin_hz)) {
    fail(fmt::format("fmax_hz: expected a finite frequency > fmin_hz ({}), found {}", fmin_hz,
                     fmax_hz));
  }
  if (samples_per_decade < 1) {
    fail(fmt::format("samples_per_decade: expected >= 1, found {}", samples_per_decade));
  }
  if (min_samples < 2) fail(fmt::format("min_samples: expected >= 2, found {}", min_samples));
  if (max_samples < min_samples) {
    fail(fmt::format("max_samples: expected >= min_samples ({}), found {}", min_samples,
                     max_samples));
  }
}

VectorXd BandSampling::frequenciesHz() const {
  validate();
  if (spacing == FrequencySpacing::kLinear) {
    return VectorXd::LinSpaced(min_samples, fmin_hz, fmax_hz);
  }
  const double decades = std::log10(fmax_hz / fmin_hz);
  const double wanted = std::ceil(decades * samples_per_decade) + 1.0;
  const auto count = static_cast<Eigen::Index>(std::min(
      static_cast<double>(max_samples), std::max(wanted, static_cast<double>(min_samples))));
  VectorXd f(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    // Both ends exactly as given.
    f[k] = k == 0 ? fmin_hz
           : k == count - 1
               ? fmax_hz
               : fmin_hz * std::pow(fmax_hz / fmin_hz,
                                    static_cast<double>(k) / static_cast<double>(count - 1));
  }
  return f;
}

FrequencyResponse sampleFunction(const MatrixFunction& f, const BandSampling& band) {
  if (!f) throw InputError("sampleFunction: no function given");
  const VectorXd hz = band.frequenciesHz();
  MatrixXcd samples;
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;
  for (Eigen::Index k = 0; k < hz.size(); ++k) {
    const MatrixXcd h = f(Complex(0.0, radPerSecondFromHz(hz[k])));
    if (k == 0) {
      rows = h.rows();
      cols = h.cols();
      if (rows < 1 || cols < 1) {
        throw InputError(fmt::format(
            "sampleFunction: the function returned a {} x {} matrix at {} Hz", rows, cols, hz[k]));
      }
      samples.resize(hz.size(), rows * cols);
    } else if (h.rows() != rows || h.cols() != cols) {
      throw InputError(fmt::format(
          "sampleFunction: the function returned a {} x {} matrix at {} Hz, but {} x {} at {} Hz",
          h.rows(), h.cols(), hz[k], rows, cols, hz[0]));
    }
    for (Eigen::Index r = 0; r < rows; ++r) {
      for (Eigen::Index c = 0; c < cols; ++c) samples(k, r * cols + c) = h(r, c);
    }
  }
  return FrequencyResponse::fromHz(hz, samples, rows, cols);
}

VectorFitResult fitFunction(const MatrixFunction& f, const BandSampling& band,
                            const VectorFitOptions& options) {
  options.validate();
  return vectorFit(sampleFunction(f, band), options);
}

OrderSelectionResult fitFunctionToTolerance(const MatrixFunction& f, const BandSampling& band,
                                            const OrderSelectionOptions& options) {
  options.validate();
  return selectOrder(sampleFunction(f, band), options);
}

RationalModel multiplyByS(const RationalModel& h) {
  h.validate();
  if (h.E.size() > 0 && h.E.cwiseAbs().maxCoeff() != 0.0) {
    throw InputError(
        "multiplyByS: the model has an s E term; s (s E) is not of the form of seed eq. 13 "
        "(fit R(s)/s with asymptote none or D)");
  }
  // s (sum c/(s-a) + D) = sum (a c)/(s-a) + sum c + s D  (seed 000, section 3).
  RationalModel r;
  r.rows = h.rows;
  r.cols = h.cols;
  r.poles = h.poles;
  r.residues.resize(h.residues.size());
  r.D = MatrixXd::Zero(h.rows, h.cols);
  r.E = h.D;
  for (Eigen::Index n = 0; n < h.order(); ++n) {
    const auto i = static_cast<std::size_t>(n);
    r.residues[i] = h.poles[n] * h.residues[i];
    if (h.poles[n].imag() > 0.0) {
      // The conjugate: computed as conj(a c) so the pair stays exactly conjugate; the two
      // residues add up to 2 Re(c).
      r.residues[i + 1] = r.residues[i].conjugate();
      r.D += 2.0 * h.residues[i].real();
      ++n;
    } else {
      r.D += h.residues[i].real();
    }
  }
  return r;
}

namespace {

FitThroughS finishThroughS(const MatrixFunction& r, const FrequencyResponse& r_samples,
                           const VectorFitResult& fitted) {
  FitThroughS out;
  out.over_s = fitted.model;
  out.summary = fitted.summary;
  out.model = multiplyByS(fitted.model);
  out.frequency_hz = r_samples.frequencyHz();
  const MatrixXcd model_values = evaluateAtSamples(out.model, r_samples.s);
  const MatrixXcd diff = model_values - r_samples.samples;
  const Eigen::Index k = r_samples.sampleCount();
  const double rms_norm = r_samples.samples.norm() / std::sqrt(static_cast<double>(k));
  out.relative_error.resize(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const double norm = r_samples.samples.row(i).norm();
    out.relative_error[i] = diff.row(i).norm() / (norm > 0.0 ? norm : rms_norm);
  }
  out.relative_rms_error = diff.norm() / r_samples.samples.norm();
  out.worst_relative_error = out.relative_error.maxCoeff();
  (void)r;
  return out;
}

/// Samples R and R/s (the band must not contain 0 Hz).
std::pair<FrequencyResponse, FrequencyResponse> sampleThroughS(const MatrixFunction& r,
                                                               const BandSampling& band) {
  if (!(band.fmin_hz > 0.0)) {
    throw InputError(fmt::format(
        "BandSampling.fmin_hz: fitting R(s)/s needs a band above 0 Hz, found fmin_hz = {}",
        band.fmin_hz));
  }
  FrequencyResponse r_samples = sampleFunction(r, band);
  FrequencyResponse over_s = r_samples;
  for (Eigen::Index k = 0; k < over_s.sampleCount(); ++k) {
    over_s.samples.row(k) /= over_s.s[k];
  }
  return {std::move(r_samples), std::move(over_s)};
}

void requireNoE(Asymptote asymptote, const char* option) {
  if (asymptote == Asymptote::kDE) {
    throw InputError(fmt::format(
        "{}.asymptote: expected none or D when fitting R(s)/s (s * sE is not of the form of seed "
        "eq. 13), found D + sE",
        option));
  }
}

}  // namespace

FitThroughS fitThroughS(const MatrixFunction& r, const BandSampling& band,
                        const VectorFitOptions& options) {
  requireNoE(options.asymptote, "VectorFitOptions");
  options.validate();
  const auto [r_samples, over_s] = sampleThroughS(r, band);
  return finishThroughS(r, r_samples, vectorFit(over_s, options));
}

FitThroughS fitThroughSToTolerance(const MatrixFunction& r, const BandSampling& band,
                                   const OrderSelectionOptions& options) {
  requireNoE(options.fit.asymptote, "OrderSelectionOptions.fit");
  options.validate();
  const auto [r_samples, over_s] = sampleThroughS(r, band);
  const OrderSelectionResult chosen = selectOrder(over_s, options);
  FitThroughS out = finishThroughS(r, r_samples, chosen.fit);
  out.order_reason = chosen.reason;
  return out;
}

}  // namespace lvstab::fit
