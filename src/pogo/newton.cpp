// lvstab pogo — internal Newton on det T(s) (seed 000 eq. 12) and residuals.
#include "newton.h"

#include <cmath>

#include <Eigen/Dense>
#include <Eigen/SVD>

namespace lvstab::pogo::detail {

NewtonResult newtonOnDeterminant(const CoupledProblem& problem, Complex s0, double omega_ref,
                                 const std::vector<Complex>& deflate, int max_iterations,
                                 double tolerance, double max_step) {
  NewtonResult out;
  out.s = s0;
  MatrixXcd t;
  MatrixXcd dt;
  Eigen::PartialPivLU<MatrixXcd> lu;
  bool done = false;
  for (int it = 0; it < max_iterations + 1; ++it) {
    problem.assembleScaledWithDerivative(out.s, omega_ref, t, dt);
    if (!t.allFinite() || !dt.allFinite()) return out;  // at a pole of R: not converged
    lu.compute(t);
    const MatrixXcd x = lu.solve(dt);
    Complex g = x.trace();
    for (const Complex& r : deflate) g -= 1.0 / (out.s - r);
    if (!std::isfinite(g.real()) || !std::isfinite(g.imag()) || g == Complex(0.0)) {
      if (done) out.further_change = 0.0;
      out.converged = done || !std::isfinite(g.real());
      return out;
    }
    Complex step = 1.0 / g;
    if (done) {  // the extra step after convergence
      out.further_change = std::abs(step) / std::max(std::abs(out.s), 1e-300);
      return out;
    }
    if (std::abs(step) > max_step) step *= max_step / std::abs(step);
    out.s -= step;
    ++out.iterations;
    if (std::abs(step) <= tolerance * std::max(std::abs(out.s), 1e-3 * omega_ref)) {
      out.converged = true;
      done = true;
    }
  }
  return out;
}

ResidualResult residualAt(const CoupledProblem& problem, Complex s, double omega_ref) {
  ResidualResult out;
  MatrixXcd t;
  const Matrix42cd r = problem.impedance(s);
  problem.assembleScaled(s, omega_ref, r, t);
  const Eigen::BDCSVD<MatrixXcd> svd(t, Eigen::ComputeThinV);
  const VectorXd& sv = svd.singularValues();
  const Eigen::Index n = sv.size();
  // Backward-error normalisation (Tisseur 2000): sigma_min(T) over the sum of the norms of
  // the terms of T, all in the scaled form.
  const double w2 = omega_ref * omega_ref;
  const double z = std::abs(s) / omega_ref;
  double coupling_norm = 0.0;
  const CouplingDofs& dd = problem.dofs();
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 2; ++j) {
      const double e = std::abs(s * r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j))) *
                       problem.dofScale()(dd.force[i]) * problem.dofScale()(dd.velocity[j]) / w2;
      coupling_norm += e * e;
    }
  const double scale = z * z * problem.scaledMassNorm() +
                       z * problem.scaledDampingNorm() / omega_ref +
                       problem.scaledStiffnessNorm() / w2 + std::sqrt(coupling_norm);
  out.relative = scale > 0.0 ? sv(n - 1) / scale : 0.0;
  const VectorXcd v = svd.matrixV().col(n - 1);
  out.x = problem.dofScale().cast<Complex>().asDiagonal() * v;
  const Complex kinetic = out.x.dot(problem.mass().cast<Complex>() * out.x);
  Complex coupling(0.0);
  const CouplingDofs& d = problem.dofs();
  if (std::abs(s) > 0.0)
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t j = 0; j < 2; ++j) {
        coupling += std::conj(out.x(d.force[i])) *
                    r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) / s *
                    out.x(d.velocity[j]);
      }
    }
  const double a = std::abs(kinetic);
  const double b = std::abs(coupling);
  out.structure_share = a + b > 0.0 ? a / (a + b) : 1.0;
  return out;
}

}  // namespace lvstab::pogo::detail
