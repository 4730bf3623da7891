#include "lvstab/fit/frequency_response.h"

#include <cmath>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"

namespace lvstab::fit {

FrequencyResponse FrequencyResponse::fromHz(const Eigen::Ref<const VectorXd>& frequency_hz,
                                            const Eigen::Ref<const MatrixXcd>& samples,
                                            Eigen::Index rows, Eigen::Index cols) {
  FrequencyResponse response;
  response.s.resize(frequency_hz.size());
  for (Eigen::Index k = 0; k < frequency_hz.size(); ++k) {
    response.s[k] = Complex(0.0, radPerSecondFromHz(frequency_hz[k]));
  }
  response.samples = samples;
  response.rows = rows;
  response.cols = cols;
  response.validate();
  return response;
}

FrequencyResponse FrequencyResponse::fromLaplace(const Eigen::Ref<const VectorXcd>& s,
                                                 const Eigen::Ref<const MatrixXcd>& samples,
                                                 Eigen::Index rows, Eigen::Index cols) {
  FrequencyResponse response;
  response.s = s;
  response.samples = samples;
  response.rows = rows;
  response.cols = cols;
  response.validate();
  return response;
}

VectorXd FrequencyResponse::omegaRadPerSecond() const { return s.imag(); }

VectorXd FrequencyResponse::frequencyHz() const { return s.imag() / kTwoPi; }

MatrixXcd FrequencyResponse::matrixAt(Eigen::Index k) const {
  MatrixXcd m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r) {
    for (Eigen::Index c = 0; c < cols; ++c) m(r, c) = samples(k, r * cols + c);
  }
  return m;
}

void FrequencyResponse::validate() const {
  if (rows < 1 || cols < 1) {
    throw InputError(fmt::format(
        "frequency response: expected a matrix of at least 1 x 1 entries, found {} x {}", rows,
        cols));
  }
  if (s.size() == 0) throw InputError("frequency response: no frequency samples");
  if (samples.rows() != s.size() || samples.cols() != rows * cols) {
    throw InputError(fmt::format(
        "frequency response: expected {} x {} samples ({} frequencies x {} x {} entries), found "
        "{} x {}",
        s.size(), rows * cols, s.size(), rows, cols, samples.rows(), samples.cols()));
  }
  for (Eigen::Index k = 0; k < s.size(); ++k) {
    const Complex sk = s[k];
    if (!std::isfinite(sk.real()) || !std::isfinite(sk.imag())) {
      throw InputError(
          fmt::format("frequency response: sample {}: frequency is not finite", k + 1));
    }
    if (sk.real() != 0.0) {
      throw InputError(fmt::format(
          "frequency response: sample {}: expected s = j omega on the imaginary axis, found s = "
          "{}{:+}j",
          k + 1, sk.real(), sk.imag()));
    }
    if (sk.imag() < 0.0) {
      throw InputError(
          fmt::format("frequency response: sample {}: expected a frequency >= 0, found {} Hz",
                      k + 1, hzFromRadPerSecond(sk.imag())));
    }
    if (k > 0 && !(sk.imag() > s[k - 1].imag())) {
      throw InputError(fmt::format(
          "frequency response: frequencies must be strictly increasing: sample {} ({} Hz) {} "
          "sample {} ({} Hz)",
          k + 1, hzFromRadPerSecond(sk.imag()),
          sk.imag() == s[k - 1].imag() ? "duplicates" : "is below", k,
          hzFromRadPerSecond(s[k - 1].imag())));
    }
    for (Eigen::Index e = 0; e < samples.cols(); ++e) {
      const Complex h = samples(k, e);
      if (!std::isfinite(h.real()) || !std::isfinite(h.imag())) {
        throw InputError(fmt::format(
            "frequency response: sample {} ({} Hz), entry ({},{}): expected a finite value, "
            "found {}{:+}j",
            k + 1, hzFromRadPerSecond(sk.imag()), e / cols + 1, e % cols + 1, h.real(), h.imag()));
      }
    }
  }
}

}  // namespace lvstab::fit
