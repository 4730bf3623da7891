// lvstab pogo — the direct method of seed 000 (the paper's reference): Newton iteration on
// det T(s) = 0 (eq. 12) from a grid of starting points over the band, with deflation of the
// roots already found. f'/f = tr(T^-1 T') with T' = 2 s M + C - L_sp (R + s R') L_qs, R' by a
// fourth-order complex difference (coupled_problem.h). It needs no fit, but it can miss
// roots and cannot prove that it found them all (no count): an analysis by the direct method
// alone is "incomplete" (analysis.h); compare its result with the exact method.
//
// The starts are capped (max_starts): a band that needs more at grid_spacing_hz gets a
// coarser grid, and the result says so (capped, requested_starts).
#pragma once

#include <vector>

#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

struct DirectOptions {
  double grid_spacing_hz = 0.5;  ///< starting frequencies every this many Hz over the band
  std::vector<double> damping_ratios = {0.02, 0.2};  ///< starting damping ratios per frequency
  int max_iterations = 50;
  double tolerance = 1e-12;  ///< relative Newton step
  int max_starts = 2000;     ///< cap on the starting points (a coarser grid beyond)
  void validate() const;
};

struct DirectResult {
  std::vector<Root> roots;  ///< distinct converged roots in the band region, sorted
  int starts = 0;
  int requested_starts = 0;  ///< what grid_spacing_hz asked for
  bool capped = false;       ///< requested_starts > max_starts: the grid was coarsened
  double spacing_hz = 0.0;   ///< the spacing used
  int converged_starts = 0;
  int evaluations = 0;  ///< Newton iterations (each: one T, T', LU)
  double seconds = 0.0;
  /// Usable with a warning: Newton from a grid of starts cannot prove that every root was
  /// found (the exact method's count can); not converged when no start converged.
  [[nodiscard]] Status outcome() const;
  [[nodiscard]] std::string briefReport() const;
  [[nodiscard]] std::string fullReport() const;
};

DirectResult solveDirect(const CoupledProblem& problem, const Band& band,
                         const DirectOptions& options);

}  // namespace lvstab::pogo
