// lvstab — a rational model of a matrix-valued frequency response, with common poles.
//
//   H(s) = sum_n  C_n / (s - a_n)  +  D  +  s E                      (seed 000, eq. 13)
//
// Poles are real, or complex in conjugate pairs. A complex pair is stored as two
// consecutive entries, the one with Im(a) > 0 first, then its conjugate, and the residue
// matrices of a pair are exact conjugates of each other, so that H(conj(s)) = conj(H(s)).
// Units are those of the data that was fitted; poles are in rad/s.
//
// Entry e of a flattened response (as in FrequencyResponse::samples) is the matrix entry
// (e / cols, e % cols): row-major order, R11 R12 R21 R22 for a 2 x 2 matrix.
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

  /// H(s) for complex s. The conjugate terms of a pair are evaluated with the same
  /// arithmetic, so evaluate(conj(s)) == conj(evaluate(s)) exactly (bit for bit).
  /// A sample exactly at a pole gives infinite entries.
  [[nodiscard]] MatrixXcd evaluate(Complex s) const;
  /// Number of poles (a conjugate pair counts two).
  [[nodiscard]] Eigen::Index order() const { return poles.size(); }
  /// True when every pole has Re(a) < 0.
  [[nodiscard]] bool isStable() const;
  /// Number of real poles (Im(a) == 0) and of conjugate pairs.
  [[nodiscard]] Eigen::Index realPoleCount() const;
  [[nodiscard]] Eigen::Index complexPairCount() const { return (order() - realPoleCount()) / 2; }

  /// Checks the contract above: sizes, finite numbers, pairs consecutive with Im > 0
  /// first and exactly conjugate poles and residues, real poles with real residues.
  /// Throws InputError saying which pole or matrix breaks it.
  void validate() const;
};

}  // namespace lvstab::fit
