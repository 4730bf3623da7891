// lvstab pogo — internal: the inner steps of the fast method (fast_method.h) (not installed;
// src/pogo and the tests only).
#pragma once

#include "lvstab/fit/rational_model.h"
#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/fast_method.h"

namespace lvstab::pogo {

/// Converts a fit of R(s)/s (fit::RationalModel, rows x cols of R, no E term) to the eq. 13
/// form.
ImpedanceFit impedanceFitFromModel(const fit::RationalModel& r_over_s, double rank_tolerance);

/// The coupled second-order system of eq. 26 in physical units.
struct AugmentedSystem {
  MatrixXd M_c, C_c, K_c;
  Eigen::Index structure_dofs = 0;
  Eigen::Index auxiliary_dofs = 0;
  Eigen::Index spurious_zero_roots = 0;  ///< from real poles
};
AugmentedSystem buildAugmentedSystem(const CoupledProblem& problem, const ImpedanceFit& fit);

/// R(s) of the fit as the guides evaluate it (fittedProblem): the residues packed once into
/// one real matrix, each evaluation one product with the terms' weights; the values of
/// ImpedanceFit::evaluate up to round-off.
ImpedanceFunction packedEvaluation(const ImpedanceFit& fit);

/// Eigenvalues of the coupled system with a given fit (steps 2–4).
FastResult solveWithFit(const CoupledProblem& problem, const ImpedanceFit& fit, double omega_ref);

}  // namespace lvstab::pogo
