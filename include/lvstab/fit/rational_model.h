// lvstab — a rational model of a matrix-valued frequency response, with common poles.
//
//   H(s) = sum_n  C_n / (s - a_n)  +  D  +  s E                      (seed 000, eq. 13)
//
// Poles are real, or complex in conjugate pairs. A complex pair is stored as two
// consecutive entries, the one with Im(a) > 0 first, then its conjugate, and the residue
// matrices of a pair are exact conjugates of each other, so that H(conj(s)) = conj(H(s)).
// Units are those of the data that was fitted; poles are in rad/s.
#pragma once

#include <vector>

#include "lvstab/core/eigen_types.h"

namespace lvstab::fit {

struct RationalModel {
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;
  VectorXcd poles;                  ///< a_n (rad/s); conjugate pairs consecutive, Im > 0 first
  std::vector<MatrixXcd> residues;  ///< C_n, rows x cols each, one per pole
  MatrixXd D;                       ///< rows x cols; zero when not fitted
  MatrixXd E;                       ///< rows x cols; zero when not fitted

  /// H(s) for complex s.
  [[nodiscard]] MatrixXcd evaluate(Complex s) const;
  /// Number of poles (a conjugate pair counts two).
  [[nodiscard]] Eigen::Index order() const { return poles.size(); }
};

}  // namespace lvstab::fit
