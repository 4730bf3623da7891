// lvstab pogo — internal: log det T^(s) for the argument-principle count (exact_method.cpp)
// (not installed; src/pogo and the tests only).
#pragma once

#include <vector>

#include "lvstab/pogo/coupled_problem.h"

namespace lvstab::pogo::detail {

/// log |det T^(s)| and arg det T^(s) (the scaled T of coupled_problem.h); `ok` false when
/// T^(s) is not finite or exactly singular.
struct LogDet {
  double log_abs = 0.0;
  double arg = 0.0;
  bool ok = true;
};

/// log det T^(s) at any s, by one of two routes that give the same value (to rounding):
/// - by modes, when the structure is classically damped (its scaled K and C are diagonal in
///   the modes of K phi = lambda M phi, M and K symmetric): with Phi^T M^ Phi = I,
///   T^_struct(s) = Phi^-T diag(d_i(s)) Phi^-1 and the coupling of rank c = dofs().cols(),
///   Sylvester's determinant identity gives
///     det T^(s) = det M^ * prod_i d_i(s) * det(I_c - (s / w^2) A diag(1 / d_i(s)) B R(s)),
///   A = Q^T Phi (c x n), B = Phi^T P (n x r), P, Q the scaled force and velocity selections:
///   O(n c r) per s instead of an O(n^3) LU of T^;
/// - by the LU of T^(s) otherwise (and at an s where the modal product is not finite, e.g.
///   exactly on an uncoupled structural root).
/// Which route LogDeterminant takes: by modes when the structure allows it, or always by LU
/// (the reference route, for tests).
enum class DeterminantRoute { kAuto, kLu };

class LogDeterminant {
 public:
  LogDeterminant(const CoupledProblem& problem, double omega_ref,
                 DeterminantRoute route = DeterminantRoute::kAuto);
  [[nodiscard]] LogDet operator()(Complex s) const;
  /// log det of the coupling factor alone, det T^(s) / (det M^ prod_i d_i(s)) (modal route
  /// only; `ok` false where the factor is not finite). Its winding around a rectangle plus
  /// zerosOfModesInside() is the winding of det T^: the uncoupled factor is a polynomial
  /// whose zeros are known in closed form, so only the coupling is tracked point by point.
  [[nodiscard]] LogDet coupling(Complex s) const;
  /// The zeros of prod_i d_i(s) (the uncoupled structural roots, rad/s) strictly inside
  /// [re_min, re_max] x [im_min, im_max] (modal route only).
  [[nodiscard]] int zerosOfModesInside(double re_min, double re_max, double im_min,
                                       double im_max) const;
  /// The zeros of prod_i d_i(s), rad/s (modal route only; empty otherwise).
  [[nodiscard]] std::vector<Complex> zerosOfModes() const;
  /// log det T^(s) by the LU of T^(s) (the reference route).
  [[nodiscard]] LogDet byLu(Complex s) const;
  /// True when the modal route is used.
  [[nodiscard]] bool modal() const { return modal_; }
  [[nodiscard]] const CoupledProblem& problem() const { return problem_; }
  [[nodiscard]] double omegaRef() const { return omega_ref_; }

 private:
  [[nodiscard]] LogDet byModes(Complex s, bool with_modes) const;

  const CoupledProblem& problem_;
  double omega_ref_;
  bool modal_ = false;
  VectorXd stiffness_;         ///< Phi^T K^ Phi (diagonal), over w^2
  VectorXd damping_;           ///< Phi^T C^ Phi (diagonal), over w
  MatrixXcd velocity_;         ///< A = Q^T Phi, c x n (complex once, not per point)
  MatrixXcd force_;            ///< B = Phi^T P, n x r
  double log_det_mass_ = 0.0;  ///< log det M^
};

}  // namespace lvstab::pogo::detail
