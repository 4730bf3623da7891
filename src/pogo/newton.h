// lvstab pogo — internal: Newton on det T(s), residuals, eigenvectors.
#pragma once

#include <optional>
#include <vector>

#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo::detail {

/// What the extra step after convergence assembled at the converged s (the same as
/// impedance(s) and assembleScaledForNewtonStep(s) would give): reused by the residual and the
/// multiplicity certificate there instead of evaluating R again.
struct AtRoot {
  MatrixXcd r;   ///< R(s)
  MatrixXcd t;   ///< scaled T(s)
  MatrixXcd dt;  ///< scaled T'(s) (the Newton derivative)
};

struct NewtonResult {
  Complex s;
  bool converged = false;
  int iterations = 0;
  double further_change = 0.0;  ///< |step| / |s| of the extra step taken after convergence
  std::optional<AtRoot> at_s;   ///< when converged by the accurate stencil: the matrices at s
};

/// Newton on f(s) = det T(s): s <- s - 1 / (f'/f), f'/f = tr(T^-1 T') (Jacobi's formula),
/// with deflation f'/f - sum_j 1/(s - r_j) of known roots r_j. Steps are capped at
/// max_step. Converged when |step| <= tolerance |s|; then one more step is taken and its
/// size reported (the eigenvalue change under further refinement). R' is one central
/// difference (3 evaluations of R per iteration); the extra step uses the converged stencil
/// (CoupledProblem::impedanceDerivative), and when it is not below 1e3 x tolerance (a pole
/// of R within the difference's step), or the iteration failed, it is redone with that
/// stencil throughout. With a known multiplicity m of the root sought, the step is
/// m / (f'/f) (Schroeder's modified Newton: quadratic on a root of multiplicity m, where the
/// plain step converges only linearly, by (m - 1) / m per step). "The converged stencil" is
/// CoupledProblem::newtonDerivative: the problem's Newton derivative when it has one (the
/// exact method attaches the fast method's fitted R', analysis.cpp), else the stencil.
NewtonResult newtonOnDeterminant(const CoupledProblem& problem, Complex s0, double omega_ref,
                                 const std::vector<Complex>& deflate, int max_iterations,
                                 double tolerance, double max_step, int multiplicity = 1);

struct ResidualResult {
  double relative = 0.0;  ///< backward error, see root.h
  VectorXcd x;            ///< approximate null vector of T(s), physical DOFs (x = D v)
  double structure_share = 1.0;
};

/// Relative residual and eigenvector at s (see root.h for the share); `r`: R(s) when known.
ResidualResult residualAt(const CoupledProblem& problem, Complex s, double omega_ref,
                          const MatrixXcd* r = nullptr);

/// n x k fixed starting vectors for inverse iteration: unit-modulus entries at golden-angle
/// phases, entry (i, j) at the angle 2.39996... (i k + j) (reproducible; no start is deficient
/// in a null space in practice).
MatrixXcd goldenAngleStart(Eigen::Index n, Eigen::Index k);

/// Damped modes of the uncoupled structure s^2 M + s C + K (Im > 0, rigid modes excluded,
/// by frequency).
std::vector<Complex> structuralModes(const CoupledProblem& problem);

}  // namespace lvstab::pogo::detail
