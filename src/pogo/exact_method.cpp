// lvstab pogo — exact refinement and completeness count (see exact_method.h).
#include "lvstab/pogo/exact_method.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "determinant_internal.h"
#include "exact_internal.h"
#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "newton.h"
#include "root_internal.h"

namespace lvstab::pogo {
namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

using detail::LogDet;
using detail::LogDeterminant;

double wrap(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a, two_pi);
  if (a > std::numbers::pi) a -= two_pi;
  if (a <= -std::numbers::pi) a += two_pi;
  return a;
}

bool inside(Complex s, double re0, double re1, double im0, double im1) {
  return s.real() > re0 && s.real() < re1 && s.imag() > im0 && s.imag() < im1;
}

/// The thresholds of the exact method in one place (relative to the scale named).
struct Tolerances {
  // Refinement and roots.
  double accept_residual = 1e-8;  ///< a converged iterate is a root only below this backward error
  double same_root = 1e-7;        ///< |a - b| <= this max(|a|, 1e-3 omega_ref): one root
  double same_root_floor = 1e-3;  ///< ... the floor of that scale, share of omega_ref
  double real_axis = 1e-11;       ///< |Im s| <= this |s|: listed as real
  double lower_half_plane = 1e-12;  ///< a candidate with Im s < -this |s| is a conjugate: skipped
  double reach = 2.0;               ///< candidates with |s| > reach omega_ref are not refined
  double max_step = 0.2;            ///< Newton steps capped at this omega_ref
  // Contour (phase tracking of det T).
  double max_phase_step = std::numbers::pi / 4.0;  ///< per accepted segment, rad
  double max_log_abs_step = 1.0;                   ///< per accepted segment (e-folds of |det T|)
  double min_segment = 1e-10;                      ///< share of an edge: below it, unresolved
  double winding_slack = 0.05;                     ///< |turns - W| above this: not an integer
  // Poles of R(s).
  double pole_window_re = 1.2;       ///< fitted poles looked at: Re within 1.2 x the region's
  double pole_window_im_low = 0.8;   ///< ... Im from 0.8 x its lower edge
  double pole_window_im_high = 1.2;  ///< ... to 1.2 x its upper edge
  int pole_iterations = 50;          ///< Newton on 1 / (u^H R v)
  double pole_step = 1e-12;          ///< converged when |step| <= this |p|
  double pole_difference = 1e-6;     ///< finite-difference step, share of |p|
  double pole_restart = 1e-9;        ///< restart offset when the fitted pole is exactly on R's
  double pole_landed = 1e-6;         ///< an overflow after a step below this |p|: on the pole
  double pole_max_move = 0.05;       ///< refined pole farther than this |p0|: not confirmed
  double pole_twin = 1e-6;  ///< fitted pole this close (share of |p|) to a refined one: the same
  double residue_radius = 1e-4;     ///< circle for the residue, share of |p|
  double residue_neighbour = 0.3;   ///< ... and at most this share of the distance to a root
  int residue_points = 32;          ///< at most this many nodes on the circle (residuePoints)
  int residue_points_min = 8;       ///< ... and at least this many
  double residue_aliasing = 1e-16;  ///< share of R's analytic part aliased into the residue
  double residue_rank = 1e-8;       ///< singular values above this share of the largest count
  // Multiplicity of a root (the winding of det T around a small square centred on it).
  double multiplicity_box = 1e-4;       ///< half-width, share of max(|s|, floor omega_ref)
  double multiplicity_neighbour = 0.3;  ///< ... at most this share of the distance to a neighbour
  int multiplicity_points = 8;          ///< starting nodes per edge
  int multiplicity_evaluations = 4000;  ///< cap on det T evaluations per root
  double null_share = 1e-7;    ///< sigma_i(T^) below this sigma_1: in the null space of a root
  int null_iterations = 4;     ///< inverse-iteration steps for the null bases (nullBasis)
  double simple_gap = 1e-6;    ///< sigma_{n-1}(T^) above this sigma_1: a one-dimensional null space
  double simple_slope = 1e-6;  ///< |u^H T^' v| |z| above this sigma_1: a simple zero of det T
  // Placement of the region.
  double edge_clearance = 1e-3;  ///< share of each edge's own scale
  double edge_move = 3.0;        ///< an edge too close to a root moves by this many clearances
  int max_edge_passes = 50;
  double lowest_edge = 0.5;  ///< the lower edge stays above this share of 2 pi fmin
};
constexpr Tolerances kTol{};

/// Damping ratios of the rows of the search grid.
constexpr std::array<double, 5> kSearchDamping = {0.005, 0.02, 0.05, 0.15, 0.4};
/// Starting offsets next to a pole of R (share of |p|).
constexpr std::array<Complex, 5> kPoleOffsets = {Complex(1e-3, 0.0), Complex(0.0, 1e-3),
                                                 Complex(-1e-3, 0.0), Complex(0.0, -1e-3),
                                                 Complex(1e-2, 1e-2)};

bool sameRoot(Complex a, Complex b, double omega_ref) {
  return std::abs(a - b) <=
         kTol.same_root * std::max(std::abs(a), kTol.same_root_floor * omega_ref);
}

bool anySame(const std::vector<Complex>& set, Complex z, double omega_ref) {
  return std::any_of(set.begin(), set.end(), [&](Complex d) { return sameRoot(d, z, omega_ref); });
}

}  // namespace

void RefineOptions::validate() const {
  if (!(tolerance >= 1e-15 && tolerance <= 1e-3)) {
    throw InputError(fmt::format(
        "pogo option refine_tolerance: expected a relative step in [1e-15, 1e-3], found {}",
        tolerance));
  }
  if (max_iterations < 1 || max_iterations > 1000) {
    throw InputError(
        fmt::format("pogo option refine_max_iterations: expected an integer in [1, 1000], found {}",
                    max_iterations));
  }
  if (contour_points < 8 || contour_points > 100000) {
    throw InputError(
        fmt::format("pogo option contour_points: expected an integer in [8, 100000], found {}",
                    contour_points));
  }
  if (max_search_starts < 10 || max_search_starts > 10000000) {
    throw InputError(fmt::format(
        "pogo option max_search_starts: expected an integer in [10, 10000000], found {}",
        max_search_starts));
  }
  if (max_contour_evaluations < 100 || max_contour_evaluations > 100000000) {
    throw InputError(fmt::format(
        "pogo option max_contour_evaluations: expected an integer in [100, 100000000], found {}",
        max_contour_evaluations));
  }
  if (search_points_per_hz < 1 || search_points_per_hz > 100) {
    throw InputError(
        fmt::format("pogo option search_points_per_hz: expected an integer in [1, 100], found {}",
                    search_points_per_hz));
  }
}

const char* toString(CompletenessStatus status) {
  switch (status) {
    case CompletenessStatus::kComplete:
      return "complete";
    case CompletenessStatus::kRecovered:
      return "complete after search";
    case CompletenessStatus::kMismatch:
      return "count mismatch";
    case CompletenessStatus::kContourFailed:
      return "contour failed";
    case CompletenessStatus::kPoleUnconfirmed:
      return "pole count unconfirmed";
    case CompletenessStatus::kNotChecked:
      return "not checked";
  }
  return "?";
}

namespace {

/// The starting nodes of an edge z0 -> z1 (parameters in (0, 1], largest first, for the stack
/// of windingAround): points_per_edge uniform nodes, and for each known root or pole of det T
/// closer to the edge's line than one uniform spacing, its projection on the edge and the two
/// points at its distance either side. A root and a pole close together on opposite sides of
/// the edge (a feed mode barely coupled: the root next to its pole of R) turn the phase by 2 pi
/// within a stretch of the edge as short as their distance to it; uniform nodes farther apart
/// see both ends at nearly the same phase and lose the turn.
std::vector<double> edgeNodes(Complex z0, Complex z1, int points_per_edge,
                              const std::vector<Complex>& known) {
  std::vector<double> nodes;
  for (int k = points_per_edge; k >= 1; --k)
    nodes.push_back(static_cast<double>(k) / points_per_edge);
  const Complex edge = z1 - z0;
  if (!(std::abs(edge) > 0.0)) return nodes;
  const double spacing = 1.0 / points_per_edge;  // as a share of the edge
  for (const Complex& z : known) {
    const Complex local = (z - z0) / edge;  // the edge is [0, 1] on the real axis
    const double distance = std::abs(local.imag());
    if (!(local.real() > 0.0 && local.real() < 1.0) || !(distance < spacing)) continue;
    for (double t : {local.real() - distance, local.real(), local.real() + distance})
      if (t > 0.0 && t < 1.0) nodes.push_back(t);
  }
  std::sort(nodes.begin(), nodes.end(), std::greater<>());
  // Nodes closer than this share of the edge are one (a segment shorter than min_segment
  // would count as unresolved).
  constexpr double kSameNode = 1e-6;
  nodes.erase(
      std::unique(nodes.begin(), nodes.end(), [](double a, double b) { return a - b < kSameNode; }),
      nodes.end());
  return nodes;
}

/// windingNumber with the known roots and poles as extra nodes (edgeNodes).
Winding windingAround(const LogDeterminant& det, double re_min, double re_max, double im_min,
                      double im_max, int points_per_edge, int max_evaluations,
                      const std::vector<Complex>& known) {
  Winding out;
  // By modes, only the coupling factor is tracked (LogDeterminant::coupling): the zeros of the
  // uncoupled factor inside are counted in closed form.
  const bool factored = det.modal();
  const auto value = [&det, factored](Complex s) { return factored ? det.coupling(s) : det(s); };
  const std::array<Complex, 5> corners = {Complex(re_min, im_min), Complex(re_max, im_min),
                                          Complex(re_max, im_max), Complex(re_min, im_max),
                                          Complex(re_min, im_min)};
  double total = 0.0;
  for (std::size_t e = 0; e < 4; ++e) {
    const Complex z0 = corners[e];
    const Complex z1 = corners[e + 1];
    struct Node {
      double t;
      LogDet v;
    };
    std::vector<Node> stack;
    // Process segments left to right: keep (t_a, v_a) and a stack of pending right ends.
    Node left{0.0, value(z0)};
    ++out.evaluations;
    if (!left.v.ok) {
      out.ok = false;
      return out;
    }
    for (const double tk : edgeNodes(z0, z1, points_per_edge, known)) {
      if (out.evaluations >= max_evaluations) {
        out.ok = false;
        out.cap_hit = true;
        return out;
      }
      stack.push_back({tk, value(z0 + tk * (z1 - z0))});
      ++out.evaluations;
    }
    while (!stack.empty()) {
      const Node right = stack.back();
      if (!right.v.ok) {
        out.ok = false;
        return out;
      }
      const double d_arg = wrap(right.v.arg - left.v.arg);
      const double d_abs = std::abs(right.v.log_abs - left.v.log_abs);
      const bool unresolved = right.t - left.t < kTol.min_segment;
      if ((std::abs(d_arg) < kTol.max_phase_step && d_abs < kTol.max_log_abs_step) || unresolved) {
        if (unresolved) out.ok = false;
        total += d_arg;
        left = right;
        stack.pop_back();
        continue;
      }
      if (out.evaluations >= max_evaluations) {
        out.ok = false;
        out.cap_hit = true;
        return out;
      }
      const double tm = 0.5 * (left.t + right.t);
      stack.push_back({tm, value(z0 + tm * (z1 - z0))});
      ++out.evaluations;
    }
  }
  const double turns = total / (2.0 * std::numbers::pi);
  out.winding = static_cast<int>(std::lround(turns));
  if (std::abs(turns - out.winding) > kTol.winding_slack) out.ok = false;
  if (factored) out.winding += det.zerosOfModesInside(re_min, re_max, im_min, im_max);
  return out;
}

}  // namespace

Winding windingNumber(const CoupledProblem& problem, double re_min, double re_max, double im_min,
                      double im_max, double omega_ref, int points_per_edge, int max_evaluations,
                      bool by_lu) {
  const detail::DeterminantRoute route =
      by_lu ? detail::DeterminantRoute::kLu : detail::DeterminantRoute::kAuto;
  return windingAround(LogDeterminant(problem, omega_ref, route), re_min, re_max, im_min, im_max,
                       points_per_edge, max_evaluations, {});
}

/// The near-zero candidates are the fast method's, not refined: a rational fit of relative
/// error e splits the double rigid-body root at s = 0 by about sqrt(e) times the scale of s,
/// and the augmentation may add an eigenvalue there that the exact T does not have. The
/// argument principle decides: when a box inside the near-zero tolerance holds as many roots of
/// the exact det T as a box holding every near-zero candidate, all the exact roots near zero
/// are within the tolerance, and they are listed as s = 0 (confirmed by the count).
void confirmNearZeroRoots(const CoupledProblem& problem, const Band& band, double omega_ref,
                          std::vector<Complex>& near_zero) {
  if (near_zero.empty()) return;
  constexpr double kBoxShare = 0.5;     ///< inner half-width: this share of the tolerance
  constexpr double kOuterMargin = 2.0;  ///< outer half-width: this times the largest candidate
  // Starting nodes per edge (16 segments); the phase tracking bisects wherever a segment
  // turns more than pi/4 (windingAround; by modes the rigid-body zeros of the uncoupled
  // factor are counted in closed form and only the coupling factor turns).
  constexpr int kBoxPointsPerEdge = 4;
  const double inner = kBoxShare * band.nearZeroRadius();
  double outer = inner;
  for (const Complex& z : near_zero) outer = std::max(outer, kOuterMargin * std::abs(z));
  const Winding w_inner =
      windingNumber(problem, -inner, inner, -inner, inner, omega_ref, kBoxPointsPerEdge);
  // Every candidate well inside the inner box: the outer box is the inner one.
  const Winding w_outer = outer > inner ? windingNumber(problem, -outer, outer, -outer, outer,
                                                        omega_ref, kBoxPointsPerEdge)
                                        : w_inner;
  if (!w_inner.ok || !w_outer.ok || w_inner.winding != w_outer.winding || w_inner.winding < 1)
    return;
  near_zero.assign(1, Complex(0.0, 0.0));
}

namespace {

/// The roots found so far (distinct, Im s >= 0) and how they are added.
class RootSet {
 public:
  RootSet(const CoupledProblem& problem, const Band& band)
      : problem_(problem), band_(band), omega_ref_(band.omegaMax()) {}

  /// Adds a Newton result as a root when its backward error is small and it is new; a root
  /// in the lower half-plane is added as its conjugate (T(conj s) = conj T(s)).
  bool add(const detail::NewtonResult& r) {
    Complex s = r.s.imag() < 0.0 ? std::conj(r.s) : r.s;
    if (std::abs(s.imag()) <= kTol.real_axis * std::abs(s)) s = Complex(s.real(), 0.0);
    if (contains(s)) return false;
    // Newton's extra step assembled R and T at r.s already: reused when s is r.s itself.
    const detail::AtRoot* at = r.at_s && s == r.s ? &*r.at_s : nullptr;
    const detail::ResidualResult res =
        detail::residualAt(problem_, s, omega_ref_, at ? &at->r : nullptr);
    if (!(res.relative <= kTol.accept_residual)) return false;  // a false convergence
    Root root;
    root.s = s;
    root.converged = r.converged;
    root.iterations = r.iterations;
    root.further_change = r.further_change;
    root.residual = res.relative;
    root.structure_share = res.structure_share;
    root.mode_shape = res.x;
    root.kind = classify(root.s, band_);
    push(root);
    if (at) at_.back() = *at;
    return true;
  }
  /// A near-zero candidate, listed as it is (not refined).
  void addUnrefined(Complex z) {
    if (contains(z)) return;
    const detail::ResidualResult res = detail::residualAt(problem_, z, omega_ref_);
    Root root;
    root.s = std::abs(z.imag()) <= kTol.real_axis * std::abs(z) ? Complex(z.real(), 0.0) : z;
    root.converged = false;  // not refined
    root.residual = res.relative;
    root.structure_share = res.structure_share;
    root.mode_shape = res.x;
    root.kind = classify(root.s, band_);  // rigid body only within the near-zero tolerance
    push(root);
  }
  [[nodiscard]] bool contains(Complex z) const { return anySame(distinct_, z, omega_ref_); }
  [[nodiscard]] const std::vector<Complex>& values() const { return distinct_; }
  [[nodiscard]] const std::vector<Root>& roots() const { return roots_; }
  /// T and T' at the i-th root as Newton's extra step assembled them (nullptr: not kept).
  [[nodiscard]] const detail::AtRoot* atRoot(std::size_t i) const {
    return i < at_.size() && at_[i] ? &*at_[i] : nullptr;
  }
  std::vector<Root> take() { return std::move(roots_); }

 private:
  void push(const Root& root) {
    roots_.push_back(root);
    distinct_.push_back(root.s);
    at_.emplace_back();
  }
  std::vector<std::optional<detail::AtRoot>> at_;
  const CoupledProblem& problem_;
  const Band& band_;
  double omega_ref_;
  std::vector<Root> roots_;
  std::vector<Complex> distinct_;
};

detail::NewtonResult newtonFrom(const CoupledProblem& problem, Complex s0, double omega_ref,
                                const std::vector<Complex>& deflate, const RefineOptions& options) {
  return detail::newtonOnDeterminant(problem, s0, omega_ref, deflate, options.max_iterations,
                                     options.tolerance, kTol.max_step * omega_ref);
}

/// Stage 1: Newton from each fast eigenvalue in reach (upper half-plane); duplicates (two
/// starts converging to one root) re-run with deflation of the roots found. Near-zero
/// candidates (the free-free rigid-body motion, |s| < 2 pi rigid_body_hz) are not refined:
/// T(0) = K is singular, so s = 0 is a multiple root on which Newton converges only
/// linearly; they do not decide POGO stability and are listed as the fast method gives them
/// (or as 0 when confirmed, confirmNearZeroRoots). Returns the band starts that converged to
/// no new root.
std::vector<Complex> refineCandidates(const CoupledProblem& problem,
                                      const std::vector<Complex>& candidates, const Band& band,
                                      const RefineOptions& options, RootSet& roots) {
  const double omega_ref = band.omegaMax();
  struct Start {
    Complex s0;
    detail::NewtonResult r;
  };
  std::vector<Start> starts;
  std::vector<Complex> near_zero;
  const double rigid_radius = radPerSecondFromHz(band.rigid_body_hz);
  for (const Complex& c : candidates) {
    if (c.imag() < -kTol.lower_half_plane * std::abs(c)) continue;
    if (std::abs(c) > kTol.reach * omega_ref) continue;
    const Complex c0(c.real(), std::max(c.imag(), 0.0));
    if (std::abs(c0) < rigid_radius) {
      near_zero.push_back(c0);
      continue;
    }
    starts.push_back({c0, newtonFrom(problem, c0, omega_ref, {}, options)});
  }
  // Duplicates: keep the start closest to its root, re-run the others with deflation.
  std::vector<std::size_t> order(starts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::abs(starts[a].r.s - starts[a].s0) < std::abs(starts[b].r.s - starts[b].s0);
  });
  std::vector<std::size_t> rerun;
  for (std::size_t i : order) {
    const detail::NewtonResult& r = starts[i].r;
    if (!r.converged || !roots.add(r)) rerun.push_back(i);
  }
  std::vector<Complex> not_converged;
  for (std::size_t i : rerun) {
    const detail::NewtonResult r =
        newtonFrom(problem, starts[i].s0, omega_ref, roots.values(), options);
    const bool dup = roots.contains(r.s.imag() < 0.0 ? std::conj(r.s) : r.s);
    const bool added = r.converged && !dup && roots.add(r);
    if (!added && !dup && classify(starts[i].s0, band) == RootKind::kBand)
      not_converged.push_back(starts[i].s0);
  }
  confirmNearZeroRoots(problem, band, omega_ref, near_zero);
  for (const Complex& z : near_zero) roots.addUnrefined(z);
  return not_converged;
}

/// An orthonormal basis of the right (or, `left`, the left) null space of T from `start`, by
/// kTol.null_iterations steps of subspace inverse iteration with the LU of T (T^-1 or T^-H,
/// orthonormalized by QR after each). nullopt when a step is not finite (T exactly singular).
std::optional<MatrixXcd> nullBasis(const Eigen::PartialPivLU<MatrixXcd>& lu,
                                   const Eigen::Ref<const MatrixXcd>& start, bool left) {
  MatrixXcd x = start;
  for (int step = 0; step < kTol.null_iterations; ++step) {
    const MatrixXcd y = left ? MatrixXcd(lu.adjoint().solve(x)) : MatrixXcd(lu.solve(x));
    if (!y.allFinite()) return std::nullopt;
    if (y.cols() == 1) {  // one vector: orthonormalized is normalized (QR's up to a phase)
      const double norm = y.norm();
      if (!(norm > 0.0)) return std::nullopt;
      x = y / norm;
      continue;
    }
    const Eigen::HouseholderQR<MatrixXcd> qr(y);
    x = qr.householderQ() * MatrixXcd::Identity(y.rows(), y.cols());
  }
  return x;
}

/// A certificate of the multiplicity k of the root z of det T, from T^(z) and T^'(z) alone: a
/// k-dimensional null space (sigma_{n-k+1..n} below kTol.null_share sigma_1, sigma_{n-k} above
/// kTol.simple_gap sigma_1) with left and right bases U, V (n x k) and U^H T' V nonsingular.
/// Then every Jordan chain of the holomorphic T at z has length 1 (semisimple), and det T has
/// a zero of order exactly k there. For k = 1 this is Jacobi's formula: adj T(z) = c v u^H with
/// c != 0, so (det T)'(z) = c u^H T' v != 0. For k > 1 (identical branches on identical nodes:
/// the modes of the branches against one another), the local Smith form of T has k factors
/// (s - z) exactly when U^H T' V is nonsingular (Gohberg, Lancaster and Rodman, Matrix
/// Polynomials, ch. 7; Guttel and Tisseur, Acta Numerica 2017, sec. 2). nullopt when the null
/// space has no clear gap or the k x k matrix is nearly singular (a defective root): the
/// winding decides.
std::optional<int> certifiedMultiplicity(const CoupledProblem& problem, Complex z, double omega_ref,
                                         const detail::AtRoot* at) {
  MatrixXcd t;
  MatrixXcd dt;
  if (at) {
    t = at->t;
    dt = at->dt;
  } else {
    problem.assembleScaledForNewtonStep(z, omega_ref, t, dt);
  }
  if (!t.allFinite() || !dt.allFinite() || t.rows() < 2) return std::nullopt;
  // sigma_i^2 as the eigenvalues of T^H T, ascending: absolute error ~ n eps sigma_1^2, so
  // sigma_i is resolved down to ~1e-7 sigma_1, the null_share below which it counts as zero;
  // the gap test at simple_gap = 1e-6 is well within (the eigenvalues only: the eigenvectors
  // of T^H T are only to eps (sigma_1 / sigma_{n-k})^2). The null bases then by inverse
  // iteration with one LU of T (nullBasis) from the golden-angle start: accurate to the ratio
  // sigma_n / sigma_{n-k} per step.
  const Eigen::SelfAdjointEigenSolver<MatrixXcd> right(t.adjoint() * t, Eigen::EigenvaluesOnly);
  if (right.info() != Eigen::Success) return std::nullopt;
  const VectorXd& lambda = right.eigenvalues();
  const Eigen::Index n = lambda.size();
  const double sigma1_sq = lambda(n - 1);
  if (!(sigma1_sq > 0.0)) return std::nullopt;
  const double null_sq = kTol.null_share * kTol.null_share * sigma1_sq;
  const double gap_sq = kTol.simple_gap * kTol.simple_gap * sigma1_sq;
  Eigen::Index k = 1;  // the root itself: sigma_n is its backward error
  while (k < n - 1 && lambda(k) <= null_sq) ++k;
  if (!(lambda(k) > gap_sq)) return std::nullopt;
  const Eigen::PartialPivLU<MatrixXcd> lu(t);
  const std::optional<MatrixXcd> v = nullBasis(lu, detail::goldenAngleStart(n, k), false);
  const std::optional<MatrixXcd> u = nullBasis(lu, detail::goldenAngleStart(n, k), true);
  if (!v || !u) return std::nullopt;  // T(z) exactly singular in floating point: the winding
  const MatrixXcd slope = u->adjoint() * dt * *v;
  const Eigen::JacobiSVD<MatrixXcd> s_svd(slope);
  const double smallest = s_svd.singularValues()(k - 1) * std::abs(z);  // dimensionless
  if (!(smallest > kTol.simple_slope * std::sqrt(sigma1_sq))) return std::nullopt;
  return static_cast<int>(k);
}

/// Multiplicity of the root z of det T: certifiedMultiplicity, else the winding of det T around
/// a square centred on z, clear of every other root and pole of det T (`neighbours`). Identical
/// branches on identical structural nodes give multiple roots (the modes of the branches against
/// one another, one per independent pattern); the count Z counts them with their multiplicity.
/// nullopt when the phase cannot be tracked.
std::optional<int> rootMultiplicity(const CoupledProblem& problem, Complex z,
                                    const std::vector<Complex>& neighbours, double omega_ref,
                                    const detail::AtRoot* at) {
  if (const std::optional<int> k = certifiedMultiplicity(problem, z, omega_ref, at)) return k;
  double h = kTol.multiplicity_box * std::max(std::abs(z), kTol.same_root_floor * omega_ref);
  for (const Complex& q : neighbours)
    if (!sameRoot(q, z, omega_ref)) h = std::min(h, kTol.multiplicity_neighbour * std::abs(q - z));
  const Winding w =
      windingNumber(problem, z.real() - h, z.real() + h, z.imag() - h, z.imag() + h, omega_ref,
                    kTol.multiplicity_points, kTol.multiplicity_evaluations,
                    true);  // by LU: an uncoupled structural root (a pole of the modal route's
                            // coupling factor) may sit next to a weakly coupled root
  if (!w.ok || w.winding < 1) return std::nullopt;
  return w.winding;
}

/// The region Omega of the count, [re0, re1] x [im0, im1].
struct Region {
  double re0 = 0, re1 = 0, im0 = 0, im1 = 0;
  [[nodiscard]] bool contains(Complex s) const { return inside(s, re0, re1, im0, im1); }
};

/// Newton on rho(s) = 1 / (u^H R(s) v), analytic with a simple zero at the pole; nullopt when
/// it does not converge within kTol.pole_iterations. The first slope by a fourth-order
/// complex-analytic difference, then secant slopes through the last two iterates (order 1.6,
/// one evaluation of R per step; rho is nearly linear next to its zero). Not the fit's R':
/// it has the fit's pole, where the iteration starts.
std::optional<Complex> refinePole(const CoupledProblem& problem, Complex p0, const VectorXcd& u,
                                  const VectorXcd& v) {
  const std::function<Complex(Complex)> rho = [&](Complex z) {
    return 1.0 / u.dot(problem.impedance(z) * v);
  };
  Complex p = p0;
  double last_step = 0.0;
  std::optional<std::pair<Complex, Complex>> previous;  ///< (p, rho(p)) of the last step
  for (int it = 0; it < kTol.pole_iterations; ++it) {
    const Complex f = rho(p);
    if (!std::isfinite(std::abs(f))) {
      // R overflows exactly on its pole (and inf * e^{-s tau} is NaN): an iterate after a
      // small step has landed on the pole; a fitted pole exactly on it restarts next to it.
      if (it > 0 && last_step <= kTol.pole_landed * std::abs(p)) return p;
      if (it > 0) return std::nullopt;
      p += Complex(kTol.pole_restart, kTol.pole_restart) * std::abs(p);
      continue;
    }
    if (f == Complex(0.0)) return p;
    Complex df;
    if (previous && previous->first != p) {
      df = (f - previous->second) / (p - previous->first);
    } else {
      const double h = kTol.pole_difference * std::abs(p);
      const Complex ih(0.0, h);
      df =
          ((rho(p + h) - rho(p - h)) - Complex(0.0, 1.0) * (rho(p + ih) - rho(p - ih))) / (4.0 * h);
    }
    if (!std::isfinite(std::abs(df)) || df == Complex(0.0)) return std::nullopt;
    const Complex step = f / df;
    previous = std::make_pair(p, f);
    p -= step;
    last_step = std::abs(step);
    if (last_step <= kTol.pole_step * std::abs(p)) return p;
  }
  return std::nullopt;
}

/// refinePole along the dominant singular vectors of the exact R at the fitted pole p0 (R
/// there is dominated by the residue of its nearest pole). Not the fit's residue: two poles
/// of R closer than the fit resolves (four identical branches: a triple pole next to a simple
/// one) get large residues of opposite sign in the fit, whose dominant direction need not see
/// either pole of R.
std::optional<Complex> refinePoleFrom(const CoupledProblem& problem, Complex p0) {
  MatrixXcd r = problem.impedance(p0);
  Complex start = p0;
  if (!r.allFinite()) {  // exactly on the pole: look from next to it
    start += Complex(kTol.pole_restart, kTol.pole_restart) * std::abs(p0);
    r = problem.impedance(start);
    if (!r.allFinite()) return std::nullopt;
  }
  const Eigen::JacobiSVD<MatrixXcd> svd(r, Eigen::ComputeThinU | Eigen::ComputeThinV);
  return refinePole(problem, p0, svd.matrixU().col(0), svd.matrixV().col(0));
}

/// Nodes of the trapezoidal rule for the residue on a circle of radius r about the pole:
/// the rule with m nodes is exact for the Laurent terms (s - p)^k, |k| < m, and aliases the
/// analytic part's term of order m, a share (r / d)^m of it for the nearest other singularity
/// (or the scale |p|) at distance d. The fewest nodes, a multiple of 4, that bring that share
/// below kTol.residue_aliasing, between kTol.residue_points_min and kTol.residue_points.
int residuePoints(double radius_over_distance) {
  const double ratio = std::clamp(radius_over_distance, 1e-300, kTol.residue_neighbour);
  const double wanted = std::ceil(std::log(kTol.residue_aliasing) / std::log(ratio));
  const int m = 4 * static_cast<int>(std::ceil(wanted / 4.0));
  return std::clamp(m, kTol.residue_points_min, kTol.residue_points);
}

/// The numerical rank of L_sp res L_qs, the forces and velocities compressed to distinct
/// DOFs: the order of the pole of det T where R has the residue `res`.
int residueOrder(const CoupledProblem& problem, const MatrixXcd& res) {
  std::vector<Eigen::Index> fd;
  std::vector<Eigen::Index> vd;
  for (Eigen::Index d : problem.dofs().forceDofs())
    if (std::find(fd.begin(), fd.end(), d) == fd.end()) fd.push_back(d);
  for (Eigen::Index d : problem.dofs().velocityDofs())
    if (std::find(vd.begin(), vd.end(), d) == vd.end()) vd.push_back(d);
  MatrixXcd b =
      MatrixXcd::Zero(static_cast<Eigen::Index>(fd.size()), static_cast<Eigen::Index>(vd.size()));
  for (std::size_t i = 0; i < problem.dofs().forceDofs().size(); ++i) {
    for (std::size_t j = 0; j < problem.dofs().velocityDofs().size(); ++j) {
      const auto fi = std::find(fd.begin(), fd.end(), problem.dofs().forceDofs()[i]) - fd.begin();
      const auto vj =
          std::find(vd.begin(), vd.end(), problem.dofs().velocityDofs()[j]) - vd.begin();
      b(fi, vj) += res(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
  }
  const Eigen::JacobiSVD<MatrixXcd> bs(b);
  int rank = 0;
  for (Eigen::Index i = 0; i < bs.singularValues().size(); ++i)
    if (bs.singularValues()(i) > kTol.residue_rank * bs.singularValues()(0)) ++rank;
  return rank;
}

/// Order of the pole p: residueOrder of the residue of R there (a circle integral). The
/// circle stays clear of
/// the roots found and of the other poles (`poles`); its nodes are set by the nearest other
/// pole (residuePoints: the roots of det T are no singularities of R).
int poleOrder(const CoupledProblem& problem, Complex p, const std::vector<Complex>& roots,
              const std::vector<Complex>& poles) {
  double radius = kTol.residue_radius * std::abs(p);
  for (const Complex& q : roots)
    if (std::abs(q - p) > 0.0) radius = std::min(radius, kTol.residue_neighbour * std::abs(q - p));
  double nearest = std::abs(p);
  for (const Complex& q : poles) {
    if (!(std::abs(q - p) > 0.0)) continue;
    radius = std::min(radius, kTol.residue_neighbour * std::abs(q - p));
    nearest = std::min(nearest, std::abs(q - p));
  }
  const int m = residuePoints(radius / nearest);
  MatrixXcd res = MatrixXcd::Zero(problem.dofs().rows(), problem.dofs().cols());
  for (int j = 0; j < m; ++j) {
    const Complex e = std::polar(radius, 2.0 * std::numbers::pi * j / m);
    res += problem.impedance(p + e) * e / static_cast<double>(m);
  }
  return residueOrder(problem, res);
}

/// Stage 2 for poles that are R's own (ImpedanceFit::exact_poles): those near the band region
/// as they are, poles a rounding apart (kTol.pole_twin: a pole of R with a rank-k residue,
/// k identical branches) one pole whose residue is the sum of theirs.
std::vector<PoleOfR> exactPolesOfR(const CoupledProblem& problem, const ImpedanceFit& fit,
                                   const Region& region) {
  std::vector<Complex> distinct;
  std::vector<MatrixXcd> residues;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k) {
    const Complex p = fit.poles(k);
    if (fit.ranks[static_cast<std::size_t>(k)] == 0 || p.imag() <= 0.0) continue;
    if (!inside(p, kTol.pole_window_re * region.re0, kTol.pole_window_re * region.re1,
                kTol.pole_window_im_low * region.im0, kTol.pole_window_im_high * region.im1))
      continue;
    const MatrixXcd& res = fit.residues[static_cast<std::size_t>(k)];
    const auto twin = std::find_if(distinct.begin(), distinct.end(), [&](Complex q) {
      return std::abs(q - p) <= kTol.pole_twin * std::abs(p);
    });
    if (twin == distinct.end()) {
      distinct.push_back(p);
      residues.push_back(res);
    } else {
      residues[static_cast<std::size_t>(twin - distinct.begin())] += res;
    }
  }
  std::vector<PoleOfR> poles;
  for (std::size_t i = 0; i < distinct.size(); ++i) {
    const int order = residueOrder(problem, residues[i]);
    if (order > 0) poles.push_back({distinct[i], order});
  }
  return poles;
}

/// Stage 2: the poles of R near the band region, from the fitted poles (a surplus pole of the
/// fit, truncated to rank 0, is no pole of R), refined on the exact R. Fitted poles that refine
/// to one pole of R (a pole of R whose residue has rank k > 1, which a fit with rank-1 residues
/// holds as k poles a rounding apart) are that one pole: its residue circle need not stay
/// clear of them. Returns the confirmed poles; a fitted pole in the region that R does not
/// confirm is counted in `unconfirmed` and named in `message`.
std::vector<PoleOfR> poleOfR(const CoupledProblem& problem, const ImpedanceFit& fit,
                             const Region& region, const std::vector<Complex>& roots,
                             double omega_ref, int& unconfirmed, std::string& message) {
  if (fit.exact_poles) return exactPolesOfR(problem, fit, region);
  // The fitted poles (rank > 0) and, for those in the window and confirmed, the pole of R.
  std::vector<std::pair<Complex, std::optional<Complex>>> fitted;
  std::vector<Complex> distinct;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k) {
    const Complex p0 = fit.poles(k);
    if (fit.ranks[static_cast<std::size_t>(k)] == 0) continue;
    fitted.emplace_back(p0, std::nullopt);
    if (p0.imag() <= 0.0) continue;
    if (!inside(p0, kTol.pole_window_re * region.re0, kTol.pole_window_re * region.re1,
                kTol.pole_window_im_low * region.im0, kTol.pole_window_im_high * region.im1))
      continue;
    // A fitted pole a rounding away from a pole of R already refined is that pole (a rank-k
    // residue held as k poles of rank 1): not refined again.
    const auto twin = std::find_if(distinct.begin(), distinct.end(), [&](Complex q) {
      return std::abs(q - p0) <= kTol.pole_twin * std::abs(p0);
    });
    if (twin != distinct.end()) {
      fitted.back().second = *twin;
      continue;
    }
    const std::optional<Complex> p = refinePoleFrom(problem, p0);
    if (!p || std::abs(*p - p0) > kTol.pole_max_move * std::abs(p0)) {
      message +=
          fmt::format("fitted pole {:.4g}{:+.4g}j not confirmed on R(s); ", p0.real(), p0.imag());
      if (region.contains(p0)) ++unconfirmed;
      continue;
    }
    fitted.back().second = p;
    if (!anySame(distinct, *p, omega_ref)) distinct.push_back(*p);
  }
  std::vector<PoleOfR> poles;
  for (const Complex& p : distinct) {
    std::vector<Complex> others;
    for (const auto& [p0, refined] : fitted)
      if (!refined || !sameRoot(*refined, p, omega_ref)) others.push_back(p0);
    for (const Complex& q : distinct)
      if (q != p) others.push_back(q);
    const int order = poleOrder(problem, p, roots, others);
    if (order > 0) poles.push_back({p, order});
  }
  return poles;
}

/// Stage 3: the region, its edges moved clear of the known roots and poles (see the header).
/// Returns false when the placement did not settle within kTol.max_edge_passes.
bool placeRegion(const Band& band, const std::vector<Complex>& known, Region& r) {
  const double d_low = kTol.edge_clearance * band.omegaMin();
  const double d_high = kTol.edge_clearance * band.omegaMax();
  const double d_side = kTol.edge_clearance * band.decayLimit();
  const double floor = kTol.lowest_edge * band.omegaMin();
  for (int pass = 0; pass < kTol.max_edge_passes; ++pass) {
    bool moved = false;
    for (const Complex& z : known) {
      const bool in_re = z.real() > r.re0 - d_side && z.real() < r.re1 + d_side;
      const bool in_im = z.imag() > r.im0 - d_low && z.imag() < r.im1 + d_high;
      if (in_re && std::abs(z.imag() - r.im0) < d_low) {
        const double down = r.im0 - kTol.edge_move * d_low;
        r.im0 = down >= floor ? down : r.im0 + kTol.edge_move * d_low;
        moved = true;
      }
      if (in_re && std::abs(z.imag() - r.im1) < d_high) {
        r.im1 += kTol.edge_move * d_high;
        moved = true;
      }
      if (in_im && std::abs(z.real() - r.re0) < d_side) {
        r.re0 -= kTol.edge_move * d_side;
        moved = true;
      }
      if (in_im && std::abs(z.real() - r.re1) < d_side) {
        r.re1 += kTol.edge_move * d_side;
        moved = true;
      }
    }
    if (!moved) return true;
  }
  return false;
}

/// Stage 4 (only when the count and the roots found differ): deflated Newton from a grid over
/// the region (kSearchDamping rows, search_points_per_hz columns per Hz, at most
/// max_search_starts starts: a coarser grid beyond) and next to each pole of R. Returns the
/// roots added inside the region.
int searchMissing(const CoupledProblem& problem, const Region& region,
                  const std::vector<Complex>& poles, const std::vector<Complex>& first, int missing,
                  const RefineOptions& options, double omega_ref, RootSet& roots, Completeness& c) {
  int added = 0;
  const auto searchFrom = [&](Complex s0) {
    const detail::NewtonResult r = newtonFrom(problem, s0, omega_ref, roots.values(), options);
    if (!r.converged) return;
    const Complex s = r.s.imag() < 0.0 ? std::conj(r.s) : r.s;
    if (!region.contains(s)) return;
    if (roots.add(r)) ++added;
  };
  for (const Complex& s0 : first) {
    if (added >= missing) break;
    searchFrom(s0);
  }
  const double f0 = hzFromRadPerSecond(region.im0);
  const double f1 = hzFromRadPerSecond(region.im1);
  const auto rows = static_cast<double>(kSearchDamping.size());
  const double wanted = std::max(2.0, (f1 - f0) * options.search_points_per_hz);
  const double allowed = std::max(2.0, std::floor(options.max_search_starts / rows) - 1.0);
  const int nf = static_cast<int>(std::min(wanted, allowed));
  if (wanted > allowed) {
    c.cap_hit = true;
    c.message += fmt::format(
        "the search grid was capped at {} starting points (a column every {:.4g} Hz instead of "
        "{:.4g} Hz); ",
        options.max_search_starts, (f1 - f0) / nf, 1.0 / options.search_points_per_hz);
  }
  for (int i = 0; i <= nf && added < missing; ++i) {
    const double wv = region.im0 + (region.im1 - region.im0) * i / nf;
    for (double zeta : kSearchDamping) {
      if (added >= missing) break;
      searchFrom(Complex(std::max(region.re0, -zeta * wv), wv));
    }
  }
  // Roots close to a pole of R (a feed-line mode barely coupled): start next to each pole.
  for (const Complex& p : poles) {
    for (const Complex& offset : kPoleOffsets) {
      if (added >= missing) break;
      searchFrom(p + std::abs(p) * offset);
    }
  }
  return added;
}

/// Stages 2-4: the argument-principle count in the band region and the search when it does
/// not match the roots found (counted with their multiplicity, one entry of `multiplicity` per
/// root of `roots`, 1 outside the region).
Completeness countInRegion(const CoupledProblem& problem, const ImpedanceFit& fit, const Band& band,
                           const RefineOptions& options, const std::vector<Complex>& search_first,
                           RootSet& roots, std::vector<int>& multiplicity) {
  const double omega_ref = band.omegaMax();
  Completeness c;
  Region region{-band.decayLimit(), band.decayLimit(), band.omegaMin(), band.omegaMax()};
  int unconfirmed_inside = 0;
  const std::vector<PoleOfR> poles =
      options.known_poles_of_r
          ? *options.known_poles_of_r
          : poleOfR(problem, fit, region, roots.values(), omega_ref, unconfirmed_inside, c.message);
  c.poles_of_r = poles;
  std::vector<Complex> known = roots.values();
  for (const PoleOfR& p : poles) known.push_back(p.p);
  // By modes the coupling factor has poles at the uncoupled structural roots: the edges stay
  // clear of them too, and they get nodes where they are near an edge (edgeNodes).
  const LogDeterminant det(problem, omega_ref);
  std::vector<Complex> near_edges = known;
  if (det.modal())
    for (const Complex& z : det.zerosOfModes()) near_edges.push_back(z);
  if (!placeRegion(band, near_edges, region)) {
    c.cap_hit = true;
    c.message += fmt::format(
        "the edges of the region could not be placed clear of every known root within {} "
        "passes; ",
        kTol.max_edge_passes);
  }
  c.region_re_min = region.re0;
  c.region_re_max = region.re1;
  c.region_im_min = region.im0;
  c.region_im_max = region.im1;
  for (const PoleOfR& p : poles) {
    if (!region.contains(p.p)) continue;
    c.poles_inside += p.order;
    c.poles.push_back(p.p);
  }
  const Winding w =
      windingAround(det, region.re0, region.re1, region.im0, region.im1, options.contour_points,
                    options.max_contour_evaluations, near_edges);
  c.contour_evaluations = w.evaluations;
  c.winding = w.winding;
  c.count = w.winding + c.poles_inside;
  const auto countFound = [&]() {
    std::vector<Complex> neighbours = known;
    for (const Complex& z : roots.values()) {
      neighbours.push_back(z);
      neighbours.push_back(std::conj(z));
    }
    int n = 0;
    for (std::size_t i = 0; i < roots.values().size(); ++i) {
      const Complex z = roots.values()[i];
      if (i == multiplicity.size()) {
        std::optional<int> m = 1;
        if (region.contains(z))
          m = rootMultiplicity(problem, z, neighbours, omega_ref, roots.atRoot(i));
        if (!m) {
          c.message += fmt::format(
              "the multiplicity of the root {:.4g}{:+.4g}j could not be tracked (taken as 1); ",
              z.real(), z.imag());
        }
        multiplicity.push_back(m.value_or(1));
      }
      if (region.contains(z)) n += multiplicity[i];
    }
    return n;
  };
  c.found = countFound();
  if (!w.ok) {
    c.status = CompletenessStatus::kContourFailed;
    c.cap_hit = c.cap_hit || w.cap_hit;
    c.message += w.cap_hit ? fmt::format(
                                 "the phase of det T(s) along the contour needed more "
                                 "than {} evaluations (cap reached)",
                                 options.max_contour_evaluations)
                           : "the phase of det T(s) could not be tracked along the contour";
  } else if (c.count == c.found) {
    c.status = CompletenessStatus::kComplete;
  } else if (c.found > c.count) {
    // More verified roots than the count: P (from the fit's poles) is short, or the contour
    // lost a turn; a search cannot fix that.
    c.status = CompletenessStatus::kMismatch;
    c.message += fmt::format(
        "argument principle counts {} roots, {} found (more than counted: a pole of R in the "
        "region may be missing from the fit); ",
        c.count, c.found);
  } else {
    c.recovered = searchMissing(problem, region, c.poles, search_first, c.count - c.found, options,
                                omega_ref, roots, c);
    c.found = countFound();
    if (c.found == c.count) {
      c.status = CompletenessStatus::kRecovered;
      c.message += fmt::format("{} root(s) missing from the fast method were found by search; ",
                               c.recovered);
    } else {
      c.status = CompletenessStatus::kMismatch;
      c.message += fmt::format("argument principle counts {} roots, {} found; ", c.count, c.found);
    }
  }
  const bool counted =
      c.status == CompletenessStatus::kComplete || c.status == CompletenessStatus::kRecovered;
  if (unconfirmed_inside > 0 && counted) {
    // P may be wrong (a pole of the fit that R does not have, or one of R placed too far
    // off): the count proves nothing.
    c.status = CompletenessStatus::kPoleUnconfirmed;
    c.message += fmt::format(
        "{} fitted pole(s) of R(s) in the region could not be confirmed on the exact R, so the "
        "pole count P is uncertain; ",
        unconfirmed_inside);
  } else if (c.cap_hit && counted) {
    // The edge placement stopped: the count holds for the region as placed, but a root may
    // sit on an edge; not proven.
    c.status = CompletenessStatus::kContourFailed;
  }
  return c;
}

/// A root of multiplicity m > 1 refined again by the modified Newton step (newton.h): the plain
/// step converges only linearly there. Kept when it stays within the square of its
/// multiplicity and lowers the backward error.
void polishMultiple(const CoupledProblem& problem, const Band& band, const RefineOptions& options,
                    int m, Root& root) {
  const double omega_ref = band.omegaMax();
  const detail::NewtonResult r =
      detail::newtonOnDeterminant(problem, root.s, omega_ref, {}, options.max_iterations,
                                  options.tolerance, kTol.max_step * omega_ref, m);
  const double box =
      kTol.multiplicity_box * std::max(std::abs(root.s), kTol.same_root_floor * omega_ref);
  if (!r.converged || !(std::abs(r.s - root.s) <= box)) return;
  const detail::ResidualResult res = detail::residualAt(problem, r.s, omega_ref);
  if (!(res.relative < root.residual)) return;
  root.s = std::abs(r.s.imag()) <= kTol.real_axis * std::abs(r.s) ? Complex(r.s.real(), 0.0) : r.s;
  root.residual = res.relative;
  root.structure_share = res.structure_share;
  root.mode_shape = res.x;
  root.further_change = r.further_change;
  root.iterations += r.iterations;
}

/// The band starts that converged to no new root, less those explained by a multiple root: a
/// root of multiplicity m is the fast method's eigenvalue m times, and up to m - 1 starts
/// within the square of its multiplicity find it already listed. When the count is complete,
/// a start inside the region is no missed root (every root there is found): an eigenvalue of
/// the fast method that det T does not have (the fit's surplus next to a pole of R, e.g. two
/// poles closer than the fit resolves); such starts are named in the completeness message.
int unexplainedStarts(const std::vector<Complex>& starts, const std::vector<Root>& roots,
                      const std::vector<int>& multiplicity, double omega_ref, Completeness& c) {
  const bool complete =
      c.status == CompletenessStatus::kComplete || c.status == CompletenessStatus::kRecovered;
  const Region region{c.region_re_min, c.region_re_max, c.region_im_min, c.region_im_max};
  int spurious = 0;
  std::vector<int> spare(multiplicity.size());
  for (std::size_t i = 0; i < spare.size(); ++i) spare[i] = multiplicity[i] - 1;
  int unexplained = 0;
  for (const Complex& s0 : starts) {
    bool explained = false;
    for (std::size_t i = 0; i < roots.size() && !explained; ++i) {
      const double box =
          kTol.multiplicity_box * std::max(std::abs(roots[i].s), kTol.same_root_floor * omega_ref);
      if (spare[i] > 0 && std::abs(s0 - roots[i].s) <= box) {
        --spare[i];
        explained = true;
      }
    }
    if (!explained && complete && region.contains(s0)) {
      ++spurious;
      explained = true;
    }
    if (!explained) ++unexplained;
  }
  if (spurious > 0) {
    c.message += fmt::format(
        "{} eigenvalue(s) of the fast method in the region are no roots of det T (the count is "
        "complete); ",
        spurious);
  }
  return unexplained;
}

}  // namespace

ExactResult refineAndCount(const CoupledProblem& problem, const std::vector<Complex>& candidates,
                           const ImpedanceFit& fit, const Band& band, const RefineOptions& options,
                           const std::vector<Complex>& search_first) {
  band.validate();
  options.validate();
  ExactResult out;
  RootSet roots(problem, band);
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<Complex> not_converged =
      refineCandidates(problem, candidates, band, options, roots);
  out.refine_seconds = secondsSince(t0);
  t0 = std::chrono::steady_clock::now();
  std::vector<int> multiplicity;
  out.completeness = countInRegion(problem, fit, band, options, search_first, roots, multiplicity);
  out.completeness_seconds = secondsSince(t0);
  std::vector<Root> distinct = roots.take();
  multiplicity.resize(distinct.size(), 1);
  for (std::size_t i = 0; i < distinct.size(); ++i)
    if (multiplicity[i] > 1) polishMultiple(problem, band, options, multiplicity[i], distinct[i]);
  out.not_converged =
      unexplainedStarts(not_converged, distinct, multiplicity, band.omegaMax(), out.completeness);
  // A root of multiplicity m is listed m times (as the fast method's eigenvalues list it).
  std::vector<Root> list;
  for (std::size_t i = 0; i < distinct.size(); ++i)
    for (int k = 0; k < multiplicity[i]; ++k) list.push_back(distinct[i]);
  for (const Root& r : list)
    if (r.kind == RootKind::kBand)
      out.max_band_residual = std::max(out.max_band_residual, r.residual);
  sortRoots(list);
  out.roots = std::move(list);
  return out;
}

}  // namespace lvstab::pogo
