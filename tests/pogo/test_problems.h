// lvstab pogo tests — small problems with closed-form characteristic equations.
#pragma once

#include <Eigen/Dense>

#include "lvstab/pogo/coupled_problem.h"

namespace lvstab::pogo::testing {

/// Roots of a polynomial c[0] + c[1] s + ... + c[n] s^n by the companion matrix
/// (independent of lvstab's solvers).
inline std::vector<Complex> polynomialRoots(const std::vector<double>& c) {
  const Eigen::Index n = static_cast<Eigen::Index>(c.size()) - 1;
  MatrixXd comp = MatrixXd::Zero(n, n);
  for (Eigen::Index i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) comp(i, n - 1) = -c[static_cast<std::size_t>(i)] / c.back();
  const Eigen::EigenSolver<MatrixXd> eig(comp, false);
  std::vector<Complex> out;
  for (Eigen::Index i = 0; i < n; ++i) out.push_back(eig.eigenvalues()(i));
  return out;
}

/// Polynomial product (coefficients low to high).
inline std::vector<double> multiply(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) out[i + j] += a[i] * b[j];
  return out;
}

/// One-mode feed line acting on a 1-DOF structure: all four forces on DOF 0, both
/// velocities from DOF 0, and only the thrust entry is non-zero:
///   R(s)(3,0) = b s / (s^2 + 2 zp wp s + wp^2) + mu s        (rational by construction)
struct OneModeLine {
  double m = 1000.0, c = 2.0 * 0.02 * 1000.0 * 60.0, k = 1000.0 * 60.0 * 60.0;
  double b = 4.0e4, zp = 0.05, wp = 55.0, mu = 30.0;

  [[nodiscard]] ImpedanceFunction impedance() const {
    const double bb = b, z = zp, w = wp, u = mu;
    return [bb, z, w, u](Complex s) {
      Matrix42cd r = Matrix42cd::Zero();
      r(3, 0) = bb * s / (s * s + 2.0 * z * w * s + w * w) + u * s;
      return r;
    };
  }
  [[nodiscard]] CoupledProblem problem() const {
    return CoupledProblem(MatrixXd::Constant(1, 1, m), MatrixXd::Constant(1, 1, c),
                          MatrixXd::Constant(1, 1, k), CouplingDofs{{0, 0, 0, 0}, {0, 0}},
                          impedance());
  }
  /// (m s^2 + c s + k)(s^2 + 2 zp wp s + wp^2) - b s^2 - mu s^2 (s^2 + 2 zp wp s + wp^2) = 0
  [[nodiscard]] std::vector<Complex> exactRoots() const {
    const std::vector<double> den = {wp * wp, 2.0 * zp * wp, 1.0};
    std::vector<double> p = multiply({k, c, m}, den);
    const std::vector<double> q = multiply({0.0, 0.0, mu}, den);
    for (std::size_t i = 0; i < q.size(); ++i) p[i] -= q[i];
    p[2] -= b;
    return polynomialRoots(p);
  }
};

}  // namespace lvstab::pogo::testing
