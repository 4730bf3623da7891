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
      MatrixXcd r = MatrixXcd::Zero(4, 2);
      r(3, 0) = bb * s / (s * s + 2.0 * z * w * s + w * w) + u * s;
      return r;
    };
  }
  [[nodiscard]] CoupledProblem problem() const {
    return CoupledProblem(MatrixXd::Constant(1, 1, m), MatrixXd::Constant(1, 1, c),
                          MatrixXd::Constant(1, 1, k), CouplingDofs{0, 0, 0}, impedance());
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

namespace lvstab::pogo::testing {

/// A 1-DOF structure against a first-order (real-pole) feed element:
///   R(s)(3,0) = b s / (s + a) + mu s;  characteristic cubic
///   (m s^2 + c s + k)(s + a) - b s^2 - mu s^2 (s + a) = 0.
struct RealPoleLine {
  double m = 1000.0, c = 2.0 * 0.03 * 1000.0 * 60.0, k = 1000.0 * 60.0 * 60.0;
  double b = 2.0e4, a = 80.0, mu = 20.0;
  [[nodiscard]] CoupledProblem problem() const {
    const double bb = b, aa = a, u = mu;
    return CoupledProblem(MatrixXd::Constant(1, 1, m), MatrixXd::Constant(1, 1, c),
                          MatrixXd::Constant(1, 1, k), CouplingDofs{0, 0, 0},
                          [bb, aa, u](Complex s) {
                            MatrixXcd r = MatrixXcd::Zero(4, 2);
                            r(3, 0) = bb * s / (s + aa) + u * s;
                            return r;
                          });
  }
  [[nodiscard]] std::vector<Complex> exactRoots() const {
    std::vector<double> p = multiply({k, c, m}, {a, 1.0});
    const std::vector<double> q = multiply({0.0, 0.0, mu}, {a, 1.0});
    for (std::size_t i = 0; i < q.size(); ++i) p[i] -= q[i];
    p[2] -= b;
    return polynomialRoots(p);
  }
};

/// A 3-mass chain (tank bottom 0, pump 1, engine 2; free–free) with Rayleigh damping and
/// a full 4 x 2 rational R(s) with two complex pole pairs and one real pole, rank-1
/// residues of R/s (as the seed reports), plus an added mass.
inline CoupledProblem threeMassProblem(double delay_s = 0.0) {
  MatrixXd m = MatrixXd::Zero(3, 3);
  m.diagonal() << 4.0e4, 2.0e3, 6.0e3;
  const double k1 = 3.0e8, k2 = 1.5e8;
  MatrixXd k(3, 3);
  k << k1, -k1, 0.0, -k1, k1 + k2, -k2, 0.0, -k2, k2;
  const MatrixXd c = 2e-4 * k + 0.0 * m;
  const std::vector<Complex> poles = {Complex(-4.0, 2.0 * 3.14159 * 14.0),
                                      Complex(-12.0, 2.0 * 3.14159 * 33.0)};
  const double real_pole = -150.0;
  Eigen::Matrix<Complex, 4, 1> u1, u2;
  u1 << Complex(2.0, 0.5), Complex(-1.0, 0.2), Complex(0.5, -0.3), Complex(3.0, 1.0);
  u2 << Complex(-0.5, 1.0), Complex(0.3, 0.1), Complex(1.5, 0.4), Complex(-2.0, 0.5);
  Eigen::Matrix<Complex, 1, 2> v1, v2;
  v1 << Complex(1.0, 0.0), Complex(0.4, -0.2);
  v2 << Complex(0.7, 0.3), Complex(-1.0, 0.0);
  const Eigen::Matrix<Complex, 4, 2> c1 = 3.0e3 * u1 * v1;
  const Eigen::Matrix<Complex, 4, 2> c2 = 5.0e3 * u2 * v2;
  MatrixXcd c3 = MatrixXcd::Zero(4, 2);
  c3(0, 0) = 4.0e4;
  c3(3, 1) = -2.0e4;
  MatrixXd added = MatrixXd::Zero(4, 2);
  added(0, 0) = 800.0;
  added(3, 1) = 50.0;
  const auto r = [=](Complex s) {
    MatrixXcd h = added.cast<Complex>();
    h += c1 / (s - poles[0]) + c1.conjugate() / (s - std::conj(poles[0]));
    h += c2 / (s - poles[1]) + c2.conjugate() / (s - std::conj(poles[1]));
    h += c3 / (s - real_pole);
    MatrixXcd out = s * h;
    if (delay_s > 0.0) out.row(3) *= std::exp(-s * delay_s);
    return out;
  };
  return CoupledProblem(m, c, k, CouplingDofs{0, 1, 2}, r);
}

}  // namespace lvstab::pogo::testing
