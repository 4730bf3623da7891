#include "lvstab/pogo/margins.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "determinant_internal.h"
#include "lvstab/core/error.h"
#include "margins_internal.h"
#include "newton.h"
#include "root_internal.h"

namespace lvstab::pogo {

namespace {

// Continuation in u (u = ln g or ln c; u = phi for the phase), then a safeguarded Newton
// on Re s(u) = 0 inside the bracket where Re s changed sign.
constexpr double kFirstStep = 0.25;               ///< first |du| (ln units or rad)
constexpr double kMaxStepLog = 1.0;               ///< largest |du| for ln g, ln c
constexpr double kMaxStepPhaseRad = 0.5;          ///< largest |du| for phi
constexpr double kMinStep = 1e-6;                 ///< |du| below this: the root is lost
constexpr double kStepGrowth = 2.0;               ///< after an easy corrector
constexpr int kEasyCorrector = 3;                 ///< corrector iterations counted easy
constexpr double kCorrectorShare = 0.5;           ///< |s - s_pred| <= this |s_pred - s_prev|
constexpr double kContinuationTolerance = 1e-11;  ///< Newton on det T during the walk
constexpr double kFinalTolerance = 1e-13;         ///< Newton on det T at the neutral point
constexpr double kStagnationShare = 1e-10;        ///< a step no smaller than the last, below this
                                                  ///< share of |s|: rounding, accepted
constexpr double kMaxRootStepShare = 0.05;        ///< |Newton step| <= this |s|
constexpr double kNullVectorShift = 1e-13;        ///< T + this ||T|| I for the null vectors
constexpr double kBracketInterior = 0.02;         ///< Newton iterate this close to an end: bisect
constexpr int kMaxFollowSteps = 200;
constexpr double kRealAxisShare = 1e-2;  ///< lost with |Im s| below this |s|: turned real ///< cap
                                         ///< on the walk to zero coupling

/// The perturbed pencil T^(s; p) (scaled as the problem's), with dT^/ds and dT^/dp; R(s)
/// and its derivative by one central difference (3 evaluations of R).
struct Pencil {
  const CoupledProblem& problem;
  double omega_ref;
  MarginParameter parameter;
  MatrixXcd damping_s;  ///< D C D of the problem (D its DOF scale)
  /// R' by the converged 4-point stencil (CoupledProblem::impedanceDerivative) instead of one
  /// central difference: for the walk to zero coupling, whose feed roots end on a pole of R
  /// (closer than the central difference's step).
  bool accurate_derivative = false;

  Pencil(const CoupledProblem& p, double w, MarginParameter which, bool accurate = false)
      : problem(p), omega_ref(w), parameter(which), accurate_derivative(accurate) {
    const VectorXd& d = p.dofScale();
    damping_s = (d.asDiagonal() * p.damping() * d.asDiagonal()).cast<Complex>();
  }

  [[nodiscard]] Complex couplingFactor(double p) const {
    switch (parameter) {
      case MarginParameter::kGain:
        return {p, 0.0};
      case MarginParameter::kPhase:
        return std::polar(1.0, p);
      case MarginParameter::kDamping:
        return {1.0, 0.0};
    }
    return {1.0, 0.0};
  }

  /// T^(s; p), dT^/ds and dT^/dp.
  void assemble(Complex s, double p, MatrixXcd& t, MatrixXcd& ds, MatrixXcd& dp) const {
    const double w2 = omega_ref * omega_ref;
    const MatrixXcd r = problem.impedance(s);
    const MatrixXcd dr = accurate_derivative || problem.hasAnalyticDerivative()
                             ? problem.impedanceDerivative(s, omega_ref)
                             : problem.impedanceDerivativeCentral(s, omega_ref);
    const Complex k = couplingFactor(p);
    MatrixXcd t_free, ds_free;
    const MatrixXcd none = MatrixXcd::Zero(r.rows(), r.cols());
    problem.assembleScaledWithDerivative(s, omega_ref, none, none, t_free, ds_free);
    const MatrixXcd kr = k * r;
    const MatrixXcd kdr = k * dr;
    problem.assembleScaledWithDerivative(s, omega_ref, kr, kdr, t, ds);
    if (parameter == MarginParameter::kDamping) {
      t += ((p - 1.0) * s / w2) * damping_s;
      ds += ((p - 1.0) / w2) * damping_s;
    }
    switch (parameter) {
      case MarginParameter::kGain:
        dp = (t - t_free) / k;  // the coupling term
        break;
      case MarginParameter::kPhase:
        dp = Complex(0.0, 1.0) * (t - t_free);
        break;
      case MarginParameter::kDamping:
        dp = (s / w2) * damping_s;
        break;
    }
  }
};

/// A root of T(s; p) and its sensitivity ds/dp there.
struct PathPoint {
  Complex s;
  Complex dsdp;
  int iterations = 0;
};

/// ds/dp = -(u^H T_p v) / (u^H T' v), u and v by inverse iteration on one LU of T (shifted
/// by a tiny multiple of the identity: T is singular to rounding at the root).
Complex sensitivity(const MatrixXcd& t, const MatrixXcd& ds, const MatrixXcd& dp) {
  const MatrixXcd shifted =
      t + Complex(kNullVectorShift * t.norm(), 0.0) * MatrixXcd::Identity(t.rows(), t.cols());
  const Eigen::PartialPivLU<MatrixXcd> lu(shifted);
  VectorXcd v = VectorXcd::Ones(t.rows());
  VectorXcd u = VectorXcd::Ones(t.rows());
  for (int k = 0; k < 2; ++k) {
    v = lu.solve(v).normalized();
    u = lu.adjoint().solve(u).normalized();
  }
  return -(u.dot(dp * v)) / (u.dot(ds * v));
}

/// Newton on det T(s; p) from s (steps capped), with ds/dp at the root from the matrices of
/// the last iteration (no further evaluation of R); nullopt when it does not converge.
std::optional<PathPoint> refineRoot(const Pencil& pencil, Complex s, double p, double tolerance,
                                    const MarginOptions& options) {
  MatrixXcd t, ds, dp;
  double last = std::numeric_limits<double>::infinity();
  for (int it = 1; it <= options.max_root_iterations; ++it) {
    pencil.assemble(s, p, t, ds, dp);
    if (!t.allFinite() || !ds.allFinite()) return std::nullopt;
    const Eigen::PartialPivLU<MatrixXcd> lu(t);
    const Complex ratio = lu.solve(ds).trace();  // f'/f = tr(T^-1 T')
    const bool on_root = !std::isfinite(std::abs(ratio)) || ratio == Complex(0.0);
    Complex step = on_root ? Complex(0.0) : -static_cast<double>(options.multiplicity) / ratio;
    const double cap = kMaxRootStepShare * std::abs(s);
    if (std::abs(step) > cap) step *= cap / std::abs(step);
    const double size = std::abs(step);
    const bool stalled = size >= last && last <= kStagnationShare * std::abs(s);
    if (on_root || stalled || size <= tolerance * std::abs(s)) {
      return PathPoint{s + step, sensitivity(t, ds, dp), it};
    }
    s += step;
    last = size;
  }
  return std::nullopt;
}

double nominalValue(MarginParameter parameter) {
  return parameter == MarginParameter::kPhase ? 0.0 : 1.0;
}

/// The continuation variable: u = ln p for the gain and the damping factor, u = phi.
struct Variable {
  MarginParameter parameter;
  [[nodiscard]] bool logarithmic() const { return parameter != MarginParameter::kPhase; }
  [[nodiscard]] double p(double u) const { return logarithmic() ? std::exp(u) : u; }
  [[nodiscard]] double dpdu(double u) const { return logarithmic() ? std::exp(u) : 1.0; }
  [[nodiscard]] double maxStep() const { return logarithmic() ? kMaxStepLog : kMaxStepPhaseRad; }
};

/// A point of the path: u, the root, ds/du.
struct Sample {
  double u = 0.0;
  Complex s;
  Complex dsdu;
};

/// The outcome of one walk in u.
struct Walk {
  bool crossed = false;
  Sample a, b;  ///< the bracket (Re s changed sign from a to b) when crossed
  bool lost = false;
  double lost_at = 0.0;
  Complex lost_s;  ///< the last root on the path
};

/// One predictor-corrector step from `cur` to u_next: the corrected point, or nullopt when
/// the corrector fails or lands on another root (further from the prediction than
/// kCorrectorShare of the step).
std::optional<PathPoint> continuationStep(const Pencil& pencil, const Variable& var,
                                          const Sample& cur, double u_next,
                                          const MarginOptions& options) {
  const Complex predicted = cur.s + cur.dsdu * (u_next - cur.u);
  std::optional<PathPoint> next =
      refineRoot(pencil, predicted, var.p(u_next), kContinuationTolerance, options);
  const bool jumped =
      next && std::abs(next->s - predicted) >
                  kCorrectorShare * std::abs(predicted - cur.s) + 1e-9 * std::abs(cur.s);
  if (jumped) return std::nullopt;
  return next;
}

/// Walks from `start` in the direction of `limit` until Re s changes sign, the limit is
/// reached, or the root is lost (the corrector fails down to kMinStep). Counts steps.
Walk walkTo(const Pencil& pencil, const Variable& var, Sample start, double limit,
            const MarginOptions& options, int& steps) {
  Walk w;
  const double direction = limit > start.u ? 1.0 : -1.0;
  double du = kFirstStep;
  Sample cur = start;
  while (direction * (limit - cur.u) > 0.0) {
    if (steps >= options.max_steps) {
      w.lost = true;
      w.lost_at = var.p(cur.u);
      return w;
    }
    ++steps;
    const double u_next =
        direction > 0.0 ? std::min(cur.u + du, limit) : std::max(cur.u - du, limit);
    const std::optional<PathPoint> next = continuationStep(pencil, var, cur, u_next, options);
    if (!next) {
      du *= 0.5;
      if (du < kMinStep) {
        w.lost = true;
        w.lost_at = var.p(cur.u);
        w.lost_s = cur.s;
        return w;
      }
      continue;
    }
    const Sample s_next{u_next, next->s, next->dsdp * var.dpdu(u_next)};
    if ((cur.s.real() < 0.0) != (s_next.s.real() < 0.0) || s_next.s.real() == 0.0) {
      w.crossed = true;
      w.a = cur;
      w.b = s_next;
      return w;
    }
    cur = s_next;
    if (next->iterations <= kEasyCorrector) du = std::min(kStepGrowth * du, var.maxStep());
  }
  return w;
}

/// Newton on Re s(u) = 0 inside the bracket [a, b] (bisection when the Newton iterate leaves
/// it or the refinement fails); the root at the neutral point refined to kFinalTolerance.
bool solveBracket(const Pencil& pencil, const Variable& var, Sample a, Sample b,
                  const MarginOptions& options, int& steps, Margin& m, Complex& neutral_s) {
  while (steps < options.max_steps) {
    ++steps;
    const Sample& near = std::abs(a.s.real()) < std::abs(b.s.real()) ? a : b;
    const double lo = std::min(a.u, b.u), hi = std::max(a.u, b.u);
    const double slope = near.dsdu.real();
    double u = slope != 0.0 ? near.u - near.s.real() / slope : 0.5 * (lo + hi);
    const double interior = kBracketInterior * (hi - lo);
    if (!(u > lo + interior && u < hi - interior)) u = 0.5 * (lo + hi);
    const Complex predicted = near.s + near.dsdu * (u - near.u);
    const std::optional<PathPoint> r =
        refineRoot(pencil, predicted, var.p(u), kFinalTolerance, options);
    if (!r) return false;
    const Sample x{u, r->s, r->dsdp * var.dpdu(u)};
    if (std::abs(x.s.real()) <= options.tolerance * std::abs(x.s)) {
      m.found = true;
      m.value = var.p(u);
      m.neutral_frequency_hz = std::abs(x.s.imag()) / (2.0 * std::numbers::pi);
      neutral_s = x.s;
      return true;
    }
    if ((x.s.real() < 0.0) == (a.s.real() < 0.0)) {
      a = x;
    } else {
      b = x;
    }
  }
  return false;
}

/// The walks of a parameter: the destabilizing direction for the gain (up for a stable root,
/// down for a growing one) and the damping factor (down for a stable root, up for a growing
/// one); both directions for the phase, the second only as far as the first crossing.
std::vector<double> walkLimits(MarginParameter parameter, bool growing,
                               const MarginOptions& options) {
  switch (parameter) {
    case MarginParameter::kGain:
      return {growing ? -std::log(options.max_gain) : std::log(options.max_gain)};
    case MarginParameter::kDamping:
      return {growing ? std::log(options.max_damping_factor)
                      : -std::log(options.max_damping_factor)};
    case MarginParameter::kPhase:
      return {std::numbers::pi, -std::numbers::pi};
  }
  return {};
}

std::string rangeText(MarginParameter parameter, double limit) {
  if (parameter == MarginParameter::kPhase) return "(-180, 180] deg";
  return limit > 0.0 ? fmt::format("[1, {}]", std::exp(limit))
                     : fmt::format("[{}, 1]", std::exp(limit));
}

}  // namespace

const char* toString(MarginParameter parameter) {
  switch (parameter) {
    case MarginParameter::kGain:
      return "gain";
    case MarginParameter::kPhase:
      return "phase";
    case MarginParameter::kDamping:
      return "damping";
  }
  return "?";
}

void MarginOptions::validate() const {
  if (max_steps < 1 || max_root_iterations < 1 || !(tolerance > 0.0) || !(max_gain > 1.0) ||
      !(max_damping_factor > 1.0) || multiplicity < 1) {
    throw InputError(
        "margin options: steps, iterations and multiplicity >= 1, tolerance > 0, maxima > 1");
  }
}

namespace {

constexpr int kMaxPolishSteps = 8;              ///< Newton steps on Re s(u) = 0 on the exact T
constexpr double kPolishJumpShare = 1e-4;       ///< exact root this far (x |s|) from the guide's:
                                                ///< another root, the guide is not trusted
constexpr double kPolishStepTolerance = 1e-13;  ///< |du| <= this max(1, |u|): u converged

/// Newton on Re s(u) = 0 on `pencil` (the exact T) from the guide's neutral point (u0, s0),
/// until the step in u is at rounding (|Re s| <= tolerance |s| alone would leave u uncertain
/// by tolerance |s| / |d Re s / du|, large where the root moves slowly with u); nullopt when
/// it does not converge or the exact root is not the guide's.
std::optional<Margin> polishNeutralPoint(const Pencil& pencil, const Variable& var, double u0,
                                         Complex s0, const MarginOptions& options, Margin m) {
  double u = u0;
  Complex s = s0;
  for (int k = 0; k < kMaxPolishSteps; ++k) {
    ++m.steps;
    const std::optional<PathPoint> r = refineRoot(pencil, s, var.p(u), kFinalTolerance, options);
    if (!r || std::abs(r->s - s) > kPolishJumpShare * std::abs(s)) return std::nullopt;
    const Complex dsdu = r->dsdp * var.dpdu(u);
    const double du = std::abs(dsdu.real()) > 0.0 ? -r->s.real() / dsdu.real() : 0.0;
    const bool neutral = std::abs(r->s.real()) <= options.tolerance * std::abs(r->s);
    if (neutral && std::abs(du) <= kPolishStepTolerance * std::max(1.0, std::abs(u))) {
      m.found = true;
      m.value = var.p(u);
      m.neutral_frequency_hz = std::abs(r->s.imag()) / (2.0 * std::numbers::pi);
      return m;
    }
    if (du == 0.0) return std::nullopt;
    s = r->s + dsdu * du;
    u += du;
  }
  return std::nullopt;
}

double variableOf(MarginParameter parameter, double value) {
  return parameter == MarginParameter::kPhase ? value : std::log(value);
}

/// The margin by the walk on `problem` (see margins.h); the root at the neutral point in
/// neutral_s when found.
Margin walkMargin(const CoupledProblem& problem, Complex s, double omega_ref,
                  MarginParameter parameter, const MarginOptions& options, Complex& neutral_s) {
  const Pencil pencil(problem, omega_ref, parameter);
  const Variable var{parameter};
  Margin m;
  m.parameter = parameter;
  const std::optional<PathPoint> root =
      refineRoot(pencil, s, nominalValue(parameter), kFinalTolerance, options);
  if (!root) {
    m.message = "the root does not converge on the exact T(s)";
    return m;
  }
  if (std::abs(root->s.real()) <= options.tolerance * std::abs(root->s)) {
    m.found = true;
    m.value = nominalValue(parameter);
    m.neutral_frequency_hz = std::abs(root->s.imag()) / (2.0 * std::numbers::pi);
    neutral_s = root->s;
    return m;
  }
  const Sample start{0.0, root->s, root->dsdp * var.dpdu(0.0)};
  const std::vector<double> limits = walkLimits(parameter, root->s.real() > 0.0, options);
  std::vector<std::string> reasons;
  bool answered = true;  ///< every walk ended with an answer (no crossing), none lost
  for (double limit : limits) {
    if (m.found) limit = std::copysign(std::min(std::abs(limit), std::abs(m.value)), limit);
    Walk w = walkTo(pencil, var, start, limit, options, m.steps);
    if (w.lost && std::abs(w.lost_s.imag()) <= kRealAxisShare * std::abs(w.lost_s)) {
      // A complex root meeting its conjugate on the real axis (a branch point of s(p)): it
      // turns real, and no oscillatory neutral point lies further along this path.
      reasons.push_back(fmt::format(
          "Re s keeps its sign until the root meets its conjugate on the real axis at {} = "
          "{:.6g} (s = {:.6g}{:+.3g}j): no oscillatory neutral point",
          toString(parameter), w.lost_at, w.lost_s.real(), w.lost_s.imag()));
      continue;
    }
    if (w.lost) {
      answered = false;
      reasons.push_back(fmt::format("the root was lost at {} = {:.6g} (s = {:.6g}{:+.6g}j)",
                                    toString(parameter), w.lost_at, w.lost_s.real(),
                                    w.lost_s.imag()));
      continue;
    }
    if (!w.crossed) {
      if (!m.found)
        reasons.push_back(fmt::format("Re s keeps its sign for {} in {}", toString(parameter),
                                      rangeText(parameter, limit)));
      continue;
    }
    Margin trial = m;
    trial.found = false;
    Complex trial_s;
    if (solveBracket(pencil, var, w.a, w.b, options, m.steps, trial, trial_s)) {
      // u to rounding (the bracket stops at |Re s| <= tolerance |s|).
      if (const std::optional<Margin> polished = polishNeutralPoint(
              pencil, var, variableOf(parameter, trial.value), trial_s, options, trial))
        trial = *polished;
      if (!m.found || std::abs(trial.value) < std::abs(m.value)) {
        trial.steps = m.steps;
        m = trial;
        neutral_s = trial_s;
      }
    } else {
      answered = false;
      reasons.push_back(
          fmt::format("Newton on Re s = 0 did not converge in {} steps", options.max_steps));
    }
  }
  if (m.found) {
    m.message.clear();
    return m;
  }
  // The whole range walked without a crossing is an answer; a lost root is not.
  m.beyond_limit = answered;
  for (const std::string& r : reasons) m.message += (m.message.empty() ? "" : "; ") + r;
  return m;
}

}  // namespace

Margin rootMargin(const CoupledProblem& problem, Complex s, double omega_ref,
                  MarginParameter parameter, const MarginOptions& options) {
  options.validate();
  Complex neutral_s;
  return walkMargin(problem, s, omega_ref, parameter, options, neutral_s);
}

Margin rootMargin(const CoupledProblem& problem, const CoupledProblem& guide, Complex s,
                  double omega_ref, MarginParameter parameter, const MarginOptions& options) {
  options.validate();
  Complex guide_s;
  const Margin g = walkMargin(guide, s, omega_ref, parameter, options, guide_s);
  // No crossing on the guide is the answer (the guide is R to the fit's accuracy): the whole
  // range walked without one, or the root lost on the way (a multiple root, a root turning
  // real), which the exact R, equal to ~1e-9, loses the same way (its message says so).
  if (!g.found) {
    Margin m = g;
    if (!m.beyond_limit) m.message += " (walked on the fast method's fit of R)";
    return m;
  }
  const Pencil pencil(problem, omega_ref, parameter);
  const std::optional<Margin> exact = polishNeutralPoint(
      pencil, Variable{parameter}, variableOf(parameter, g.value), guide_s, options, g);
  if (exact) return *exact;
  Complex neutral_s;
  Margin m = walkMargin(problem, s, omega_ref, parameter, options, neutral_s);
  m.steps += g.steps;
  return m;
}

RootMargins rootMargins(const CoupledProblem& problem, Complex s, double omega_ref,
                        const MarginOptions& options) {
  return {rootMargin(problem, s, omega_ref, MarginParameter::kGain, options),
          rootMargin(problem, s, omega_ref, MarginParameter::kPhase, options),
          rootMargin(problem, s, omega_ref, MarginParameter::kDamping, options)};
}

RootMargins rootMargins(const CoupledProblem& problem, const CoupledProblem& guide, Complex s,
                        double omega_ref, const MarginOptions& options) {
  return {rootMargin(problem, guide, s, omega_ref, MarginParameter::kGain, options),
          rootMargin(problem, guide, s, omega_ref, MarginParameter::kPhase, options),
          rootMargin(problem, guide, s, omega_ref, MarginParameter::kDamping, options)};
}

std::optional<Complex> followToUncoupled(const CoupledProblem& problem, Complex s, double omega_ref,
                                         double min_gain, const MarginOptions& options) {
  const Pencil pencil(problem, omega_ref, MarginParameter::kGain, true);
  const std::optional<PathPoint> start =
      refineRoot(pencil, s, 1.0, kContinuationTolerance, options);
  if (!start) return std::nullopt;
  // The walk in u = ln g towards ln min_gain, adaptive steps with the null-vector predictor.
  const Variable var{MarginParameter::kGain};
  const double limit = std::log(min_gain);
  Sample cur{0.0, start->s, start->dsdp};
  double du = kFirstStep;
  int steps = 0;
  while (cur.u > limit) {
    if (++steps > kMaxFollowSteps) return std::nullopt;
    const double u_next = std::max(cur.u - du, limit);
    const std::optional<PathPoint> next = continuationStep(pencil, var, cur, u_next, options);
    if (!next) {
      du *= 0.5;
      if (du < kMinStep) return std::nullopt;
      continue;
    }
    cur = Sample{u_next, next->s, next->dsdp * var.dpdu(u_next)};
    if (next->iterations <= kEasyCorrector) du = std::min(kStepGrowth * du, var.maxStep());
  }
  return cur.s;
}

namespace {

/// The zeros of det(s^2 M + s C + K): in closed form from the modes when the structure is
/// classically damped (LogDeterminant::zerosOfModes: each mode's s^2 + c s + k = 0), else the
/// eigenvalues of the companion form, M factorized once.
std::vector<Complex> uncoupledZeros(const CoupledProblem& problem) {
  const detail::LogDeterminant modal(problem, 1.0);
  if (modal.modal()) return modal.zerosOfModes();
  const Eigen::Index n = problem.size();
  const Eigen::PartialPivLU<MatrixXd> m(problem.mass());
  MatrixXd a = MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -m.solve(problem.stiffness());
  a.bottomRightCorner(n, n) = -m.solve(problem.damping());
  const Eigen::EigenSolver<MatrixXd> es(a, false);
  const VectorXcd& z = es.eigenvalues();
  return {z.data(), z.data() + z.size()};
}

}  // namespace

/// Damped modes of the uncoupled structure (Im > 0, rigid modes excluded, by frequency).
std::vector<Complex> detail::structuralModes(const CoupledProblem& problem) {
  const std::vector<Complex> zeros = uncoupledZeros(problem);
  std::vector<Complex> modes;
  constexpr double kRigidShare = 1e-6;  ///< |s| below this share of the largest: rigid
  double largest = 0.0;
  for (const Complex& z : zeros) largest = std::max(largest, std::abs(z));
  for (const Complex& z : zeros) {
    if (z.imag() > 0.0 && std::abs(z) > kRigidShare * largest) modes.push_back(z);
  }
  std::sort(modes.begin(), modes.end(),
            [](Complex a1, Complex b1) { return a1.imag() < b1.imag(); });
  return modes;
}

namespace {

std::string modeText(const char* what, std::size_t index, Complex z) {
  return fmt::format("{} mode {} ({:.3f} Hz, damping {:.4f})", what, index + 1,
                     z.imag() / (2.0 * std::numbers::pi), -z.real() / std::abs(z));
}

}  // namespace

void nameByContinuation(const CoupledProblem& problem, const std::vector<Complex>& feed_poles,
                        double omega_ref, std::vector<Root>& roots) {
  const std::vector<Complex> structure = detail::structuralModes(problem);
  std::vector<Complex> feed;
  for (const Complex& p : feed_poles)
    if (p.imag() > 0.0) feed.push_back(p);
  std::sort(feed.begin(), feed.end(), [](Complex a1, Complex b1) { return a1.imag() < b1.imag(); });
  const auto nearest = [](const std::vector<Complex>& set, Complex z, std::size_t& at) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < set.size(); ++i) {
      const double d = std::abs(set[i] - z);
      if (d < best) {
        best = d;
        at = i;
      }
    }
    return best;
  };
  for (std::size_t i = 0; i < roots.size(); ++i) {
    Root& root = roots[i];
    if (root.kind != RootKind::kBand) continue;
    if (i > 0 && roots[i - 1].s == root.s) {  // a multiple root's copy: named with the first
      root.feed_origin = roots[i - 1].feed_origin;
      root.origin_s = roots[i - 1].origin_s;
      root.origin = roots[i - 1].origin;
      continue;
    }
    MarginOptions walk;
    walk.multiplicity = listedMultiplicity(roots, i);
    std::optional<Complex> end;
    try {
      end = followToUncoupled(problem, root.s, omega_ref, 1e-6, walk);
    } catch (const InputError&) {
      return;  // R(s) known only on the imaginary axis (a measured element): no continuation
    }
    if (!end) continue;
    std::size_t is = 0, jf = 0;
    const double ds = nearest(structure, *end, is);
    const double df = nearest(feed, *end, jf);
    if (!std::isfinite(std::min(ds, df))) continue;
    root.feed_origin = df < ds;
    root.origin_s = root.feed_origin ? feed[jf] : structure[is];
    root.origin = root.feed_origin ? modeText("feed", jf, feed[jf])
                                   : modeText("structure", is, structure[is]);
  }
}

}  // namespace lvstab::pogo
