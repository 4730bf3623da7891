// lvstab pogo — the exact method (beyond seed 000): the fast eigenvalues refined on the
// exact, possibly transcendental T(s) of eq. 11, and a proof of completeness.
//
// Refinement: Newton on det T (f'/f = tr(T^-1 T'), Jacobi's formula), started at each fast
// eigenvalue; duplicates (two starts converging to one root) are re-run with deflation.
// Residual: sigma_min(T^(s)) / sigma_max(T^(s)) of the scaled T (coupled_problem.h).
//
// Completeness: the argument principle on the boundary of the band region
//   Omega = {Re s in [-decay, +decay], Im s in [2 pi fmin, 2 pi fmax]}:
//   W = (1/2 pi) Delta arg det T(s) around dOmega = Z - P,
// with Z the zeros (roots) and P the poles of det T inside. The poles of det T are poles of
// R(s) (the propulsion-only modes with the structure held fixed): each fitted pole of R/s
// in Omega is refined on the exact R, and its order is the numerical rank of the residue of
// L_sp R L_qs there (a small circle integral). Z = W + P is compared with the number of
// distinct roots found in Omega; if they differ, Omega is searched with deflated Newton
// from a grid and the count repeated.
//
// Placement of Omega: an edge closer to a known root or pole than a clearance (1e-3 of the
// edge's own scale: 2 pi fmin for the lower edge, 2 pi fmax for the upper, the decay limit
// for the sides) is moved by three clearances, outward; the lower edge never below half of
// 2 pi fmin (there it moves inward), so Omega stays in the upper half-plane for any band.
//
// Caps (each reported in Completeness::message, and a cap hit makes the count unproven):
// the contour's evaluations (max_contour_evaluations), the edge placement passes (50), the
// search's starting points (max_search_starts: a coarser grid when the band needs more),
// Newton's iterations (max_iterations; a band start that does not converge is counted in
// ExactResult::not_converged) and the refinement of each pole of R (50 iterations).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

/// A pole of R(s) near the band region, refined on the exact R, with its order as a pole of
/// det T (the rank of L_sp residue L_qs).
struct PoleOfR {
  Complex p;
  int order = 0;
};

struct RefineOptions {
  double tolerance = 1e-12;  ///< Newton stops when |step| <= tolerance |s|
  int max_iterations = 40;
  int contour_points = 16;       ///< initial samples per edge of the contour (adaptive after)
  int search_points_per_hz = 1;  ///< grid of the search for missing roots (per Hz and row)
  int max_search_starts = 5000;  ///< cap on the search's starting points (a coarser grid beyond)
  int max_contour_evaluations = 200000;  ///< cap on det T evaluations along the contour
  /// The poles of R near the band region from an earlier analysis of the same R and band
  /// (Completeness::poles_of_r; set by a sweep with SweepOptions::constant_impedance): taken
  /// as they are instead of being found again. Empty pointer: found from the fit.
  std::shared_ptr<const std::vector<PoleOfR>> known_poles_of_r;
  void validate() const;
};

enum class CompletenessStatus {
  kComplete,         ///< count matches the roots found
  kRecovered,        ///< count matched after a search found the missing roots
  kMismatch,         ///< count and roots found still differ
  kContourFailed,    ///< the contour could not be resolved (root on the boundary?)
  kPoleUnconfirmed,  ///< a fitted pole of R in the region is not one of the exact R: P uncertain
  kNotChecked,
};
const char* toString(CompletenessStatus status);

struct Completeness {
  CompletenessStatus status = CompletenessStatus::kNotChecked;
  int winding = 0;       ///< W = Z - P
  int poles_inside = 0;  ///< P (with multiplicity)
  int count = 0;         ///< Z = W + P
  int found = 0;         ///< roots found inside, with their multiplicity
  int recovered = 0;     ///< roots added by the search
  int contour_evaluations = 0;
  bool cap_hit = false;  ///< a cap (contour, edge placement, search grid) was reached
  double region_re_min = 0, region_re_max = 0, region_im_min = 0, region_im_max = 0;
  std::vector<Complex> poles;       ///< the refined poles of R(s) inside
  std::vector<PoleOfR> poles_of_r;  ///< every pole of R near the region the count looked at
  std::string message;
};

struct ExactResult {
  std::vector<Root> roots;  ///< Im s >= 0, classified for the band, sorted (root.h)
  Completeness completeness;
  int not_converged = 0;  ///< band starts whose refinement did not converge
  double max_band_residual = 0.0;
  double refine_seconds = 0.0;
  double completeness_seconds = 0.0;
  /// Ok when the count proves completeness and every band start converged; incomplete on a
  /// count mismatch, an unresolved contour or an unconfirmed pole.
  [[nodiscard]] Status outcome() const;
  [[nodiscard]] std::string briefReport() const;
  [[nodiscard]] std::string fullReport() const;
};

/// Refines the candidates (Im >= 0 used) on the exact T, classifies, counts. When the count
/// finds roots missing, the search tries `search_first` (e.g. a sweep's previous roots)
/// before its grid.
ExactResult refineAndCount(const CoupledProblem& problem, const std::vector<Complex>& candidates,
                           const ImpedanceFit& fit, const Band& band, const RefineOptions& options,
                           const std::vector<Complex>& search_first = {});

}  // namespace lvstab::pogo
