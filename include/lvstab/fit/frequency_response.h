// lvstab — sampled frequency response of a matrix-valued transfer function.
#pragma once

#include "lvstab/core/eigen_types.h"

namespace lvstab::fit {

/// H(s_k) at K points s_k = j omega_k on the imaginary axis, for a rows x cols matrix.
///
/// `samples` is K x (rows * cols); column e holds the matrix entry (e / cols, e % cols)
/// (row-major: R11 R12 R21 R22 for 2 x 2). The frequencies are strictly increasing and
/// non-negative (omega_k >= 0); the model fitted to them is real (H(conj s) = conj H(s)),
/// so negative frequencies are implied and must not be given.
struct FrequencyResponse {
  VectorXcd s;        ///< s_k = j omega_k (rad/s), K entries
  MatrixXcd samples;  ///< K x (rows * cols)
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;

  /// From frequencies in Hz (s_k = j 2 pi f_k). Validates (see validate()).
  static FrequencyResponse fromHz(const Eigen::Ref<const VectorXd>& frequency_hz,
                                  const Eigen::Ref<const MatrixXcd>& samples, Eigen::Index rows,
                                  Eigen::Index cols);
  /// From Laplace points s_k = j omega_k. Validates (see validate()).
  static FrequencyResponse fromLaplace(const Eigen::Ref<const VectorXcd>& s,
                                       const Eigen::Ref<const MatrixXcd>& samples,
                                       Eigen::Index rows, Eigen::Index cols);

  [[nodiscard]] Eigen::Index sampleCount() const { return s.size(); }
  [[nodiscard]] Eigen::Index entryCount() const { return rows * cols; }
  /// omega_k (rad/s) and f_k (Hz).
  [[nodiscard]] VectorXd omegaRadPerSecond() const;
  [[nodiscard]] VectorXd frequencyHz() const;
  /// H(s_k) as a rows x cols matrix.
  [[nodiscard]] MatrixXcd matrixAt(Eigen::Index k) const;

  /// Throws InputError with a precise message when: rows or cols < 1; the samples matrix
  /// is not K x (rows * cols); there are no samples; an s_k is not finite, not on the
  /// imaginary axis or has omega < 0; the frequencies are not strictly increasing
  /// (duplicate or unsorted, naming both samples); a sample is NaN or infinite (naming the
  /// sample, its frequency and the matrix entry).
  void validate() const;
};

}  // namespace lvstab::fit
