// lvstab pogo — internal: continuation to zero coupling (margins.h), the naming of roots (not
// installed; src/pogo and the tests only).
#pragma once

#include <optional>
#include <vector>

#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/margins.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

/// Follows the root s of T(s; g) from g = 1 down to g = min_gain (geometric steps, Newton
/// on det T at each with the null-vector predictor); nullopt when it is lost. At g -> 0 a
/// root tends either to a root of the uncoupled structure s^2 M + s C + K or to a pole of R.
std::optional<Complex> followToUncoupled(const CoupledProblem& problem, Complex s, double omega_ref,
                                         double min_gain = 1e-6, const MarginOptions& options = {});

/// Names the band roots of `roots` by continuation to zero coupling: each gets the nearest of
/// the uncoupled structure's damped modes (structure mode k, counted from 1 by frequency,
/// rigid modes excluded) and the poles of R with Im > 0 (feed mode j, from 1 by frequency).
void nameByContinuation(const CoupledProblem& problem, const std::vector<Complex>& feed_poles,
                        double omega_ref, std::vector<Root>& roots);

}  // namespace lvstab::pogo
