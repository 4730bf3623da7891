#include "lvstab/pogo/margins.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "lvstab/core/error.h"

namespace lvstab::pogo {

namespace {

constexpr double kMaxPhaseStepRad = 0.3;
constexpr double kMaxRelativeParameterStep = 0.5;  ///< |dg| <= 0.5 g, |dc| <= 0.5 max(c, 1)
constexpr double kRootTolerance = 1e-14;           ///< Newton on det T: |step| <= this |s|
constexpr double kMaxRootStepShare = 0.05;         ///< |Newton step| <= this |s|
constexpr double kInverseIterationShift = 1e-10;   ///< relative shift of s for the null vectors

/// The perturbed pencil at parameter value p: T^ (scaled as the problem's) and its
/// derivatives in s and in p at s.
struct Pencil {
  const CoupledProblem& problem;
  double omega_ref;
  MarginParameter parameter;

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
  [[nodiscard]] double dampingFactor(double p) const {
    return parameter == MarginParameter::kDamping ? p : 1.0;
  }

  MatrixXcd mass_s, damping_s;  ///< D M D and D C D of the problem (D its DOF scale)

  Pencil(const CoupledProblem& p, double w, MarginParameter which)
      : problem(p), omega_ref(w), parameter(which) {
    const VectorXd& d = p.dofScale();
    mass_s = (d.asDiagonal() * p.mass() * d.asDiagonal()).cast<Complex>();
    damping_s = (d.asDiagonal() * p.damping() * d.asDiagonal()).cast<Complex>();
  }

  /// T^(s; p), dT^/ds and dT^/dp.
  void assemble(Complex s, double p, MatrixXcd& t, MatrixXcd& ds, MatrixXcd& dp) const {
    const double w2 = omega_ref * omega_ref;
    MatrixXcd t_full, ds_full, t_free;
    problem.assembleScaledWithDerivative(s, omega_ref, t_full, ds_full);
    problem.assembleScaled(s, omega_ref, Matrix42cd::Zero(), t_free);
    const MatrixXcd ds_free = (2.0 * s / w2) * mass_s + (1.0 / w2) * damping_s;
    const MatrixXcd coupling = t_full - t_free;       // -s L_sp R L_qs, scaled
    const MatrixXcd coupling_ds = ds_full - ds_free;  // its derivative in s
    const Complex k = couplingFactor(p);
    const double c = dampingFactor(p);
    t = t_free + ((c - 1.0) * s / w2) * damping_s + k * coupling;
    ds = ds_free + ((c - 1.0) / w2) * damping_s + k * coupling_ds;
    switch (parameter) {
      case MarginParameter::kGain:
        dp = coupling;
        break;
      case MarginParameter::kPhase:
        dp = Complex(0.0, 1.0) * k * coupling;
        break;
      case MarginParameter::kDamping:
        dp = (s / w2) * damping_s;
        break;
    }
  }
};

/// Newton on det T(s; p) from s; returns the refined root (or nullopt).
std::optional<Complex> refineRoot(const Pencil& pencil, Complex s, double p,
                                  const MarginOptions& options) {
  MatrixXcd t, ds, dp;
  for (int it = 0; it < options.max_root_iterations; ++it) {
    pencil.assemble(s, p, t, ds, dp);
    const Eigen::PartialPivLU<MatrixXcd> lu(t);
    const Complex ratio = lu.solve(ds).trace();                              // f'/f = tr(T^-1 T')
    if (!std::isfinite(std::abs(ratio)) || ratio == Complex(0.0)) return s;  // on the root
    Complex step = -1.0 / ratio;
    const double cap = kMaxRootStepShare * std::abs(s);
    if (std::abs(step) > cap) step *= cap / std::abs(step);
    s += step;
    if (std::abs(step) <= kRootTolerance * std::abs(s)) return s;
  }
  return std::nullopt;
}

/// ds/dp = -(u^H T_p v) / (u^H T' v) at a root, u and v by inverse iteration on one LU.
Complex rootSensitivity(const Pencil& pencil, Complex s, double p) {
  MatrixXcd t, ds, dp;
  pencil.assemble(s, p, t, ds, dp);
  // Inverse iteration needs T(s) near-singular, not exactly: shift off an exact root.
  MatrixXcd t_shifted, ds_unused, dp_unused;
  pencil.assemble(s * (1.0 + kInverseIterationShift), p, t_shifted, ds_unused, dp_unused);
  const Eigen::PartialPivLU<MatrixXcd> lu(t_shifted);
  VectorXcd v = VectorXcd::Ones(t.rows());
  VectorXcd u = VectorXcd::Ones(t.rows());
  const MatrixXcd th = t_shifted.adjoint();
  const Eigen::PartialPivLU<MatrixXcd> lu_h(th);
  for (int k = 0; k < 3; ++k) {
    v = lu.solve(v).normalized();
    u = lu_h.solve(u).normalized();
  }
  return -(u.dot(dp * v)) / (u.dot(ds * v));
}

double nominalValue(MarginParameter parameter) {
  return parameter == MarginParameter::kPhase ? 0.0 : 1.0;
}

/// Keeps p in its domain and the step within its cap.
double limitStep(MarginParameter parameter, double p, double step) {
  const double cap = parameter == MarginParameter::kPhase
                         ? kMaxPhaseStepRad
                         : kMaxRelativeParameterStep * std::max(std::abs(p), 1.0);
  step = std::clamp(step, -cap, cap);
  if (parameter != MarginParameter::kPhase && p + step <= 0.0) step = -0.5 * p;
  return step;
}

/// The last two parameter values with Re s of opposite signs (regula falsi bracket).
struct Bracket {
  double p_neg = 0.0, f_neg = 0.0, p_pos = 0.0, f_pos = 0.0;
  bool has_neg = false, has_pos = false;
  void update(double p, double f) {
    if (f < 0.0) {
      p_neg = p;
      f_neg = f;
      has_neg = true;
    } else if (f > 0.0) {
      p_pos = p;
      f_pos = f;
      has_pos = true;
    }
  }
  [[nodiscard]] bool valid() const { return has_neg && has_pos; }
  [[nodiscard]] bool contains(double p) const {
    return p > std::min(p_neg, p_pos) && p < std::max(p_neg, p_pos);
  }
  [[nodiscard]] double secant() const { return p_neg - f_neg * (p_pos - p_neg) / (f_pos - f_neg); }
};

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
      !(max_damping_factor > 1.0)) {
    throw InputError("margin options: steps and iterations >= 1, tolerance > 0, maxima > 1");
  }
}

Margin rootMargin(const CoupledProblem& problem, Complex s, double omega_ref,
                  MarginParameter parameter, const MarginOptions& options) {
  options.validate();
  const Pencil pencil(problem, omega_ref, parameter);
  Margin m;
  m.parameter = parameter;
  double p = nominalValue(parameter);
  const double limit =
      parameter == MarginParameter::kGain ? options.max_gain : options.max_damping_factor;
  Bracket bracket;
  for (m.steps = 0; m.steps < options.max_steps; ++m.steps) {
    const std::optional<Complex> root = refineRoot(pencil, s, p, options);
    if (!root) {
      m.message = fmt::format("the root was lost at {} = {}", toString(parameter), p);
      return m;
    }
    s = *root;
    if (std::abs(s.real()) <= options.tolerance * std::abs(s)) {
      m.found = true;
      m.value = p;
      m.neutral_frequency_hz = std::abs(s.imag()) / (2.0 * std::numbers::pi);
      return m;
    }
    const Complex dsdp = rootSensitivity(pencil, s, p);
    if (!(std::abs(dsdp.real()) > 0.0) || !std::isfinite(dsdp.real())) {
      m.message =
          fmt::format("Re s does not change with the parameter (ds/dp = {} {}j at s = {} {}j)",
                      dsdp.real(), dsdp.imag(), s.real(), s.imag());
      return m;
    }
    double step = limitStep(parameter, p, -s.real() / dsdp.real());
    // Safeguard: once Re s changed sign between two parameter values, the neutral point lies
    // between them; a Newton step leaving that bracket is replaced by the secant step.
    bracket.update(p, s.real());
    if (bracket.valid() && !bracket.contains(p + step)) step = bracket.secant() - p;
    s += dsdp * step;  // predictor for the next refinement
    p += step;
    if (parameter == MarginParameter::kPhase && std::abs(p) > std::numbers::pi) {
      m.message = "no rotation in (-pi, pi] makes the root neutral";
      return m;
    }
    if (parameter != MarginParameter::kPhase && (p > limit || p < 1.0 / limit)) {
      m.beyond_limit = true;
      m.message = fmt::format("the root does not reach the axis for {} in [{}, {}]",
                              toString(parameter), 1.0 / limit, limit);
      return m;
    }
  }
  m.message = fmt::format("not converged in {} steps", options.max_steps);
  return m;
}

RootMargins rootMargins(const CoupledProblem& problem, Complex s, double omega_ref,
                        const MarginOptions& options) {
  return {rootMargin(problem, s, omega_ref, MarginParameter::kGain, options),
          rootMargin(problem, s, omega_ref, MarginParameter::kPhase, options),
          rootMargin(problem, s, omega_ref, MarginParameter::kDamping, options)};
}

std::optional<Complex> followToUncoupled(const CoupledProblem& problem, Complex s, double omega_ref,
                                         double min_gain, const MarginOptions& options) {
  constexpr double kGainStep = 0.7;  ///< g <- 0.7 g
  const Pencil pencil(problem, omega_ref, MarginParameter::kGain);
  double g = 1.0;
  while (g > min_gain) {
    const double next = std::max(min_gain, kGainStep * g);
    const Complex dsdg = rootSensitivity(pencil, s, g);
    const Complex predicted = std::isfinite(std::abs(dsdg)) ? s + dsdg * (next - g) : s;
    const std::optional<Complex> root = refineRoot(pencil, predicted, next, options);
    if (!root) return std::nullopt;
    s = *root;
    g = next;
  }
  return s;
}

namespace {

/// Damped modes of the uncoupled structure (Im > 0, by frequency): eigenvalues of the
/// companion form of s^2 M + s C + K, M factorized once.
std::vector<Complex> structuralModes(const CoupledProblem& problem) {
  const Eigen::Index n = problem.size();
  const Eigen::PartialPivLU<MatrixXd> m(problem.mass());
  MatrixXd a = MatrixXd::Zero(2 * n, 2 * n);
  a.topRightCorner(n, n).setIdentity();
  a.bottomLeftCorner(n, n) = -m.solve(problem.stiffness());
  a.bottomRightCorner(n, n) = -m.solve(problem.damping());
  const Eigen::EigenSolver<MatrixXd> es(a, false);
  std::vector<Complex> modes;
  constexpr double kRigidShare = 1e-6;  ///< |s| below this share of the largest: rigid
  double largest = 0.0;
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i)
    largest = std::max(largest, std::abs(es.eigenvalues()(i)));
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const Complex z = es.eigenvalues()(i);
    if (z.imag() > 0.0 && std::abs(z) > kRigidShare * largest) modes.push_back(z);
  }
  std::sort(modes.begin(), modes.end(),
            [](Complex a1, Complex b1) { return a1.imag() < b1.imag(); });
  return modes;
}

std::string modeText(const char* what, std::size_t index, Complex z) {
  return fmt::format("{} mode {} ({:.3f} Hz, damping {:.4f})", what, index + 1,
                     z.imag() / (2.0 * std::numbers::pi), -z.real() / std::abs(z));
}

}  // namespace

void nameByContinuation(const CoupledProblem& problem, const std::vector<Complex>& feed_poles,
                        double omega_ref, std::vector<Root>& roots) {
  const std::vector<Complex> structure = structuralModes(problem);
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
  for (Root& root : roots) {
    if (root.kind != RootKind::kBand) continue;
    std::optional<Complex> end;
    try {
      end = followToUncoupled(problem, root.s, omega_ref);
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
