// lvstab pogo — the coupled structure–propulsion problem of seed 000, eq. 11:
//
//   T(s) = s^2 M + s C + K - s L_sp R(s) L_qs,      det T(s) = 0  (eq. 12)
//
// M, C, K: structural matrices (n x n, SI). R(s): the velocity impedance of the feed system,
// one row per force, one column per velocity (F = R(s) xdot, seed eq. 8). L_sp puts force
// row i on CouplingDofs::forceDofs()[i] (one feed system: F1, F2 on the tank-bottom DOF, F3
// on the pump DOF, F4 on the thrust DOF); L_qs picks for column j the velocity of
// velocityDofs()[j] (tank bottom, pump, the other nodes the feed elements move with).
//
// The problem is an immutable description; solvers (direct_method.h, fast_method.h,
// exact_method.h) work on it. Internally every evaluation is done in scaled form,
//   T^(s) = D T(s) D / omega_ref^2,  D = diag(1 / sqrt(M_ii)),
// which has the same roots and makes residuals independent of units.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "lvstab/core/coupling_dofs.h"
#include "lvstab/core/eigen_types.h"

namespace lvstab::pogo {

/// R(s): the velocity impedance, dofs().rows() x dofs().cols(), for any complex s (seed eq. 8).
using ImpedanceFunction = std::function<MatrixXcd(Complex)>;

class CoupledProblem {
 public:
  /// Throws InputError on inconsistent sizes, non-finite entries, indices out of range,
  /// a non-symmetric or non-positive mass diagonal, or an empty impedance.
  CoupledProblem(MatrixXd mass, MatrixXd damping, MatrixXd stiffness, CouplingDofs dofs,
                 ImpedanceFunction impedance, std::vector<std::string> dof_labels = {});

  [[nodiscard]] Eigen::Index size() const { return mass_.rows(); }
  [[nodiscard]] const MatrixXd& mass() const { return mass_; }
  [[nodiscard]] const MatrixXd& damping() const { return damping_; }
  [[nodiscard]] const MatrixXd& stiffness() const { return stiffness_; }
  [[nodiscard]] const CouplingDofs& dofs() const { return dofs_; }
  [[nodiscard]] const std::vector<std::string>& dofLabels() const { return labels_; }
  /// D = diag(1/sqrt(M_ii)) used for scaling.
  [[nodiscard]] const VectorXd& dofScale() const { return scale_; }

  /// Frobenius norms of D M D, D C D, D K D (for backward errors).
  [[nodiscard]] double scaledMassNorm() const { return mass_s_.norm(); }
  [[nodiscard]] double scaledDampingNorm() const { return damping_s_.norm(); }
  [[nodiscard]] double scaledStiffnessNorm() const { return stiffness_s_.norm(); }

  /// R(s) of the propulsion system. Throws InternalError when the function's value does not
  /// have dofs().rows() x dofs().cols() entries.
  [[nodiscard]] MatrixXcd impedance(Complex s) const;
  /// dR/ds: the analytic derivative when the problem has one (withImpedance(r, dr), e.g. a
  /// rational fit of R); otherwise by a fourth-order complex-analytic difference (R
  /// holomorphic off its poles):
  ///   R'(s) ~ [R(s+h) - R(s-h) - i (R(s+ih) - R(s-ih))] / (4h),  error O(h^4 R^(5)),
  /// h = 1e-5 max(|s|, omega_ref / 100), divided by 8 until two successive steps agree to
  /// 1e-7 (truncation ~ (h/d)^4 for a pole of R at distance d; round-off ~ eps |R| / h).
  [[nodiscard]] MatrixXcd impedanceDerivative(Complex s, double omega_ref) const;

  /// dR/ds by one central difference, [R(s+h) - R(s-h)] / (2h), h = 1e-8 max(|s|, omega_ref
  /// / 100): two evaluations of R, relative error about (h/d)^2 for a pole of R at distance d
  /// plus (error of R) / 1e-8 of round-off (about 1e-6 for R accurate to 1e-14) — the
  /// derivative of a Newton iteration (whose root is fixed by T itself, not by T'), not a
  /// value to report.
  [[nodiscard]] MatrixXcd impedanceDerivativeCentral(Complex s, double omega_ref) const;

  /// Scaled T^(s) (see the header comment) into t (resized to n x n).
  void assembleScaled(Complex s, double omega_ref, MatrixXcd& t) const;
  /// Scaled T^(s) with an arbitrary impedance value r (= R(s)).
  void assembleScaled(Complex s, double omega_ref, const Eigen::Ref<const MatrixXcd>& r,
                      MatrixXcd& t) const;
  /// Scaled T^(s) and dT^/ds.
  void assembleScaledWithDerivative(Complex s, double omega_ref, MatrixXcd& t, MatrixXcd& dt) const;
  /// Scaled T^(s) and dT^/ds with given values r = R(s) and dr = R'(s).
  void assembleScaledWithDerivative(Complex s, double omega_ref,
                                    const Eigen::Ref<const MatrixXcd>& r,
                                    const Eigen::Ref<const MatrixXcd>& dr, MatrixXcd& t,
                                    MatrixXcd& dt) const;
  /// Scaled T^(s) and dT^/ds with R' by impedanceDerivativeCentral (3 evaluations of R).
  void assembleScaledForNewton(Complex s, double omega_ref, MatrixXcd& t, MatrixXcd& dt) const;

  /// The R' that forms Newton steps on det T: the approximation given by
  /// withNewtonDerivative when there is one, else impedanceDerivative. A Newton iteration's
  /// fixed point is a root of T itself whatever R' it uses (the step is 1 / tr(T^-1 T') and
  /// T^-1 is unbounded at a root), so an R' with a relative error e only slows the quadratic
  /// convergence to a rate ~ e; values that are reported (sensitivities, ds/dp) use
  /// impedanceDerivative.
  [[nodiscard]] MatrixXcd newtonDerivative(Complex s, double omega_ref) const;
  /// Scaled T^(s) and dT^/ds with R' by newtonDerivative.
  void assembleScaledForNewtonStep(Complex s, double omega_ref, MatrixXcd& t, MatrixXcd& dt) const;
  [[nodiscard]] bool hasAnalyticDerivative() const { return static_cast<bool>(derivative_); }
  /// True when Newton steps have an R' of their own (withNewtonDerivative) or an analytic one.
  [[nodiscard]] bool hasNewtonDerivative() const {
    return static_cast<bool>(newton_derivative_) || static_cast<bool>(derivative_);
  }

  /// The same structure with another impedance (e.g. a rational fit of R), and optionally
  /// its analytic derivative dR/ds.
  [[nodiscard]] CoupledProblem withImpedance(ImpedanceFunction impedance,
                                             ImpedanceFunction derivative = {}) const;
  /// The same problem (the same R) whose Newton steps use `approximate_derivative` for R'
  /// (e.g. the derivative of the fast method's rational fit: one evaluation of R per step
  /// instead of nine).
  [[nodiscard]] CoupledProblem withNewtonDerivative(ImpedanceFunction approximate_derivative) const;

 private:
  MatrixXd mass_, damping_, stiffness_;
  MatrixXd mass_s_, damping_s_, stiffness_s_;  // D M D, D C D, D K D
  CouplingDofs dofs_;
  ImpedanceFunction impedance_;
  ImpedanceFunction derivative_;         ///< analytic R' (empty: by differences)
  ImpedanceFunction newton_derivative_;  ///< R' for Newton steps only (empty: derivative)
  std::vector<std::string> labels_;
  VectorXd scale_;
};

}  // namespace lvstab::pogo
