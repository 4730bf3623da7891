// lvstab pogo — internal: the argument-principle count of the exact method (exact_method.h) (not
// installed; src/pogo and the tests only).
#pragma once

#include "lvstab/pogo/coupled_problem.h"

namespace lvstab::pogo {

/// Winding number of det T around the rectangle [re_min, re_max] x [im_min, im_max]
/// (counter-clockwise), by adaptive phase tracking of det T^(s); `ok` false when a step
/// could not be resolved (`cap_hit`: after max_evaluations evaluations of det T).
struct Winding {
  int winding = 0;
  int evaluations = 0;
  bool ok = true;
  bool cap_hit = false;
};
/// `by_lu`: det T^ by its LU at every point (the reference route) instead of by modes when
/// the structure is classically damped (determinant_internal.h).
Winding windingNumber(const CoupledProblem& problem, double re_min, double re_max, double im_min,
                      double im_max, double omega_ref, int points_per_edge,
                      int max_evaluations = 200000, bool by_lu = false);

}  // namespace lvstab::pogo
