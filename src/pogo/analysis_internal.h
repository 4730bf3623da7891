// lvstab pogo — internal: stages of the analysis (analysis.h) (not installed; src/pogo and the
// tests only).
#pragma once

#include <vector>

#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

/// Roots of the fast eigenvalues (Im >= 0), classified with residuals on the rational T.
std::vector<Root> fastRoots(const CoupledProblem& problem, const FastResult& fast,
                            const Band& band);

/// The problem on which the naming continuation walks: the fast method's fit (R' analytic)
/// when it guides (its worst entry's error at most 1e-4), else `problem` itself.
CoupledProblem namingProblem(const CoupledProblem& problem, const FastResult* fast);

}  // namespace lvstab::pogo
