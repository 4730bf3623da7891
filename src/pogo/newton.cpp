// lvstab pogo — internal Newton on det T(s) (seed 000 eq. 12) and residuals.
#include "newton.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/SVD>

namespace lvstab::pogo::detail {

namespace {
// Backward errors above this come from an SVD (s is not a root; see residualAt).
constexpr double kSharpResidual = 1e-8;
/// The check step after a central-difference convergence must be below this many times the
/// tolerance (relative), or the iteration is redone with the converged stencil.
constexpr double kCheckedStepShare = 1e3;
}  // namespace

namespace {

/// The Newton iteration; R' by one central difference unless `accurate` (see
/// newtonOnDeterminant).
NewtonResult newtonIteration(const CoupledProblem& problem, Complex s0, double omega_ref,
                             const std::vector<Complex>& deflate, int max_iterations,
                             double tolerance, double max_step, bool accurate, int multiplicity) {
  NewtonResult out;
  out.s = s0;
  MatrixXcd t;
  MatrixXcd dt;
  Eigen::PartialPivLU<MatrixXcd> lu;
  bool done = false;
  for (int it = 0; it < max_iterations + 1; ++it) {
    // The extra step after convergence always with the converged stencil: it checks the
    // root the central difference led to (a pole of R within the difference's step makes
    // that derivative wrong).
    MatrixXcd r_s;
    if (accurate || done) {
      r_s = problem.impedance(out.s);  // as assembleScaledForNewtonStep, R kept for at_s
      problem.assembleScaledWithDerivative(out.s, omega_ref, r_s,
                                           problem.newtonDerivative(out.s, omega_ref), t, dt);
    } else {
      problem.assembleScaledForNewton(out.s, omega_ref, t, dt);
    }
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
    Complex step = static_cast<double>(multiplicity) / g;
    if (done) {  // the extra step after convergence
      out.further_change = std::abs(step) / std::max(std::abs(out.s), 1e-300);
      if (!accurate && out.further_change > kCheckedStepShare * tolerance) {
        out.converged = false;  // the central difference misled it
      }
      out.at_s = AtRoot{std::move(r_s), t, dt};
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

}  // namespace

NewtonResult newtonOnDeterminant(const CoupledProblem& problem, Complex s0, double omega_ref,
                                 const std::vector<Complex>& deflate, int max_iterations,
                                 double tolerance, double max_step, int multiplicity) {
  // The converged stencil throughout: with the central difference the refinement of a root
  // within ~1e-6 |s| of a pole of R (tests/pogo/exact_method_test.cpp, the rigid-structure
  // limit) converged to another root; newtonIteration(..., false) is kept for that study.
  return newtonIteration(problem, s0, omega_ref, deflate, max_iterations, tolerance, max_step, true,
                         multiplicity);
}

MatrixXcd goldenAngleStart(Eigen::Index n, Eigen::Index k) {
  constexpr double kGoldenAngle = 2.399963229728653;
  MatrixXcd x(n, k);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < k; ++j) {
      const double angle = kGoldenAngle * static_cast<double>(i * k + j);
      x(i, j) = Complex(std::cos(angle), std::sin(angle));
    }
  return x;
}

ResidualResult residualAt(const CoupledProblem& problem, Complex s, double omega_ref,
                          const MatrixXcd* r_known) {
  ResidualResult out;
  MatrixXcd t;
  const MatrixXcd r = r_known ? *r_known : problem.impedance(s);
  problem.assembleScaled(s, omega_ref, r, t);
  const Eigen::Index n = t.rows();
  // Backward-error normalisation (Tisseur 2000): sigma_min(T) over the sum of the norms of
  // the terms of T, all in the scaled form.
  const double w2 = omega_ref * omega_ref;
  const double z = std::abs(s) / omega_ref;
  double coupling_norm = 0.0;
  const CouplingDofs& dd = problem.dofs();
  for (Eigen::Index i = 0; i < r.rows(); ++i)
    for (Eigen::Index j = 0; j < r.cols(); ++j) {
      const double e = std::abs(s * r(i, j)) *
                       problem.dofScale()(dd.forceDofs()[static_cast<std::size_t>(i)]) *
                       problem.dofScale()(dd.velocityDofs()[static_cast<std::size_t>(j)]) / w2;
      coupling_norm += e * e;
    }
  const double scale = z * z * problem.scaledMassNorm() +
                       z * problem.scaledDampingNorm() / omega_ref +
                       problem.scaledStiffnessNorm() / w2 + std::sqrt(coupling_norm);
  // The approximate null vector v by two steps of inverse iteration with one LU of T(s)
  // from a fixed start; ||T v|| / ||v|| is the backward error of the pair (s, v), an upper
  // bound on sigma_min(T) that is sharp at a root (there sigma_min / sigma_2 ~ 1e-14, so
  // the iteration settles in one step). Only when it is not small (s is no root) is
  // sigma_min itself computed, by an SVD.
  VectorXcd v = goldenAngleStart(n, 1);
  double residual = std::numeric_limits<double>::infinity();
  const Eigen::PartialPivLU<MatrixXcd> lu(t);
  for (int step = 0; step < 2; ++step) {
    VectorXcd w = lu.solve(v);
    const double norm = w.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) break;
    v = w / norm;
    const VectorXcd tv = t * v;
    double sum = 0.0;  // ||T v||, summed by hand (GCC 12 -Wnull-dereference on .norm() here)
    for (Eigen::Index i = 0; i < n; ++i) sum += std::norm(tv(i));
    residual = std::sqrt(sum);
  }
  if (!(residual <= kSharpResidual * scale)) {
    const Eigen::BDCSVD<MatrixXcd> svd(t, Eigen::ComputeThinV);
    residual = svd.singularValues()(n - 1);
    v = svd.matrixV().col(n - 1);
  }
  out.relative = scale > 0.0 ? residual / scale : 0.0;
  out.x = problem.dofScale().cast<Complex>().asDiagonal() * v;
  const Complex kinetic = out.x.dot(problem.mass().cast<Complex>() * out.x);
  Complex coupling(0.0);
  const CouplingDofs& d = problem.dofs();
  if (std::abs(s) > 0.0)
    for (Eigen::Index i = 0; i < r.rows(); ++i) {
      for (Eigen::Index j = 0; j < r.cols(); ++j) {
        coupling += std::conj(out.x(d.forceDofs()[static_cast<std::size_t>(i)])) * r(i, j) / s *
                    out.x(d.velocityDofs()[static_cast<std::size_t>(j)]);
      }
    }
  const double a = std::abs(kinetic);
  const double b = std::abs(coupling);
  out.structure_share = a + b > 0.0 ? a / (a + b) : 1.0;
  return out;
}

}  // namespace lvstab::pogo::detail
