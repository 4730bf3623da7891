// lvstab pogo — the analysis driver (see analysis.h).
#include "lvstab/pogo/analysis.h"

#include "lvstab/pogo/margins.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "analysis_internal.h"
#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "margins_internal.h"
#include "newton.h"
#include "root_internal.h"

namespace lvstab::pogo {

const char* toString(Method method) {
  switch (method) {
    case Method::kDirect:
      return "direct";
    case Method::kFast:
      return "fast";
    case Method::kExact:
      return "exact";
    case Method::kAll:
      return "all";
  }
  return "?";
}

Method methodFromString(const std::string& name) {
  if (name == "direct") return Method::kDirect;
  if (name == "fast") return Method::kFast;
  if (name == "exact") return Method::kExact;
  if (name == "all") return Method::kAll;
  throw InputError(fmt::format(
      "pogo option method: expected one of direct, fast, exact, all, found '{}'", name));
}

const char* toString(MarginScope scope) {
  switch (scope) {
    case MarginScope::kNone:
      return "none";
    case MarginScope::kBand:
      return "band";
    case MarginScope::kAll:
      return "all";
  }
  return "?";
}

MarginScope marginScopeFromString(const std::string& name) {
  if (name == "none") return MarginScope::kNone;
  if (name == "band") return MarginScope::kBand;
  if (name == "all") return MarginScope::kAll;
  throw InputError(
      fmt::format("pogo option margins: expected one of none, band, all, found '{}'", name));
}

const char* toString(PogoStatus status) {
  switch (status) {
    case PogoStatus::kOk:
      return "ok";
    case PogoStatus::kIncomplete:
      return "incomplete";
    case PogoStatus::kNotConverged:
      return "not converged";
    case PogoStatus::kFailed:
      return "failed";
  }
  return "?";
}

void PogoOptions::validate() const {
  band.validate();
  fast.validate();
  refine.validate();
  direct.validate();
}

int PogoResult::bandRootCount() const {
  return static_cast<int>(std::count_if(roots.begin(), roots.end(),
                                        [](const Root& r) { return r.kind == RootKind::kBand; }));
}

std::vector<Root> fastRoots(const CoupledProblem& problem, const FastResult& fast,
                            const Band& band) {
  const CoupledProblem rational =
      problem.withImpedance([fit = fast.fit](Complex s) { return fit.evaluate(s); });
  std::vector<Root> out;
  for (const Complex& z : fast.eigenvalues) {
    if (z.imag() < 0.0) continue;
    Root r;
    r.s = z;
    if (std::abs(z.imag()) <= 1e-11 * std::abs(z)) r.s = Complex(z.real(), 0.0);
    r.kind = classify(r.s, band);
    if (r.kind == RootKind::kBand || r.kind == RootKind::kOutsideBand) {
      const detail::ResidualResult res = detail::residualAt(rational, r.s, band.omegaMax());
      r.residual = res.relative;
      r.structure_share = res.structure_share;
    } else {
      r.residual = detail::residualAt(rational, r.s, band.omegaMax()).relative;
    }
    out.push_back(r);
  }
  sortRoots(out);
  return out;
}

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Up to this many DOFs the structure's reach is a dense generalized eigensolve.
constexpr Eigen::Index kDenseReachLimit = 600;
/// Power iteration beyond it: at most this many steps, stopped at this relative change.
constexpr int kPowerIterations = 300;
constexpr double kPowerTolerance = 1e-4;

/// lambda_max of L^-1 K L^-T (M = L L^T) by power iteration from a fixed start.
double largestEigenvalueByPowerIteration(const MatrixXd& k, const MatrixXd& m) {
  const Eigen::LLT<MatrixXd> llt(m);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  VectorXd v(k.rows());
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = 1.0 + 0.5 * std::sin(static_cast<double>(i));
  v.normalize();
  double lambda = 0.0;
  for (int it = 0; it < kPowerIterations; ++it) {
    const VectorXd y = llt.matrixU().solve(v);
    const VectorXd z = k * y;
    const VectorXd w = llt.matrixL().solve(z);
    const double next = v.dot(w);
    const double norm = w.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return next;
    v = w / norm;
    const bool settled = std::abs(next - lambda) <= kPowerTolerance * std::abs(next);
    lambda = next;
    if (settled) break;
  }
  return lambda;
}

std::string hzText(double f) {
  return std::isfinite(f) ? fmt::format("{:.4g} Hz", f) : std::string("unbounded");
}

/// The warning when the band is beyond the model (ModelReach).
std::string reachWarning(const ModelReach& reach, const Band& band) {
  return fmt::format(
      "the band {:.4g}-{:.4g} Hz exceeds what the model resolves: its highest structural "
      "frequency is {} and its highest feed-system frequency {}; roots above the lower of "
      "them are not the vehicle's (lower fmax to at most {})",
      band.fmin_hz, band.fmax_hz, hzText(reach.structure_max_hz),
      std::isfinite(reach.feed_max_hz)
          ? hzText(reach.feed_max_hz)
          : std::string("none (a distributed line, delay or measured element has no highest "
                        "mode)"),
      hzText(reach.resolvedHz()));
}

/// The warning when the band is above one part's highest mode but not above both.
std::string partReachWarning(const ModelReach& reach, const Band& band) {
  const bool structure_short = band.fmax_hz > reach.structure_max_hz;
  return fmt::format(
      "the band {:.4g}-{:.4g} Hz reaches above the {}'s highest mode ({}): the vehicle's {} "
      "modes above it are not in the model, so roots there may be missing or misplaced",
      band.fmin_hz, band.fmax_hz, structure_short ? "structure" : "feed system",
      hzText(structure_short ? reach.structure_max_hz : reach.feed_max_hz),
      structure_short ? "structural" : "feed-line");
}

std::string joined(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) out += (out.empty() ? "" : "; ") + p;
  return out;
}

/// A fit accurate enough to guide the exact method: its R' forms Newton steps, the margins
/// and the naming walk on it. A worse fit (e.g. a band the fit's order cap cannot resolve)
/// leaves every iteration on the exact R and its difference stencils.
constexpr double kGuidingFitError = 1e-4;  ///< worst entry's relative RMS error of the fit

bool fitGuides(const FastResult* fast) { return fast && fast->fit_error <= kGuidingFitError; }
bool fitGuides(const PogoResult& out) { return fitGuides(out.fast ? &*out.fast : nullptr); }

/// Margins of the roots the scope selects (R(s) known only on the imaginary axis: none).
void addMargins(const CoupledProblem& problem, double omega_ref, MarginScope scope,
                PogoResult& out) {
  // The walks on the fast method's fit, the neutral points on the exact R (margins.h).
  const std::optional<CoupledProblem> guide =
      fitGuides(out) ? std::optional<CoupledProblem>(fittedProblem(problem, out.fast->fit))
                     : std::nullopt;
  for (std::size_t i = 0; i < out.roots.size(); ++i) {
    const Root& r = out.roots[i];
    const bool outside = r.kind == RootKind::kOutsideBand;
    const bool wanted =
        r.kind == RootKind::kBand || (outside && (r.growing() || scope == MarginScope::kAll));
    if (!wanted || !r.converged) continue;
    if (i > 0 && out.roots[i - 1].s == r.s) {  // a multiple root's copy (exact_method.h)
      out.margins[i] = out.margins[i - 1];
      continue;
    }
    try {
      MarginOptions mo;
      mo.multiplicity = listedMultiplicity(out.roots, i);
      out.margins[i] = guide ? rootMargins(problem, *guide, r.s, omega_ref, mo)
                             : rootMargins(problem, r.s, omega_ref, mo);
    } catch (const InputError&) {
      return;
    }
  }
}
}  // namespace

CoupledProblem namingProblem(const CoupledProblem& problem, const FastResult* fast) {
  return fitGuides(fast) ? fittedProblem(problem, fast->fit) : problem;
}

double ModelReach::resolvedHz() const {
  if (std::isnan(structure_max_hz)) return feed_max_hz;
  return std::max(structure_max_hz, feed_max_hz);
}

bool ModelReach::resolves(const Band& band) const {
  if (std::isnan(structure_max_hz)) return true;  // not known: not checked
  return band.fmax_hz <= resolvedHz();
}

bool ModelReach::resolvesEveryPart(const Band& band) const {
  const bool structure = std::isnan(structure_max_hz) || band.fmax_hz <= structure_max_hz;
  return structure && band.fmax_hz <= feed_max_hz;
}

double highestStructuralFrequencyHz(const CoupledProblem& problem) {
  const VectorXd& d = problem.dofScale();
  const MatrixXd m = d.asDiagonal() * problem.mass() * d.asDiagonal();
  const MatrixXd k = d.asDiagonal() * problem.stiffness() * d.asDiagonal();
  if (!m.allFinite() || !k.allFinite()) return std::numeric_limits<double>::quiet_NaN();
  double lambda = std::numeric_limits<double>::quiet_NaN();
  if (problem.size() <= kDenseReachLimit) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(k, m, Eigen::EigenvaluesOnly);
    if (es.info() == Eigen::Success) lambda = es.eigenvalues().maxCoeff();
  } else {
    lambda = largestEigenvalueByPowerIteration(k, m);
  }
  if (!std::isfinite(lambda)) return std::numeric_limits<double>::quiet_NaN();
  return hzFromRadPerSecond(std::sqrt(std::max(lambda, 0.0)));
}

namespace {

/// An exact band root and a direct root this close (relative) are the same root (method all).
constexpr double kDirectMatchShare = 1e-6;

/// The solvers a method runs.
struct SolverSet {
  bool fast = false;
  bool exact = false;
  bool direct = false;
};

SolverSet solversOf(Method method) {
  return SolverSet{method != Method::kDirect, method == Method::kExact || method == Method::kAll,
                   method == Method::kDirect || method == Method::kAll};
}

/// The reasons found for a status other than kOk (kIncomplete first, then kNotConverged).
struct StatusReasons {
  std::vector<std::string> incomplete;
  std::string not_converged;
};

/// The model's reach against the band: a warning and a reason for kIncomplete when short.
void checkReach(const CoupledProblem& problem, const PogoOptions& options, double feed_max_hz,
                PogoResult& out, StatusReasons& reasons) {
  out.reach.structure_max_hz = highestStructuralFrequencyHz(problem);
  out.reach.feed_max_hz = feed_max_hz;
  if (!out.reach.resolves(options.band)) {
    out.warnings.push_back(reachWarning(out.reach, options.band));
    reasons.incomplete.push_back(out.warnings.back());
  } else if (!out.reach.resolvesEveryPart(options.band)) {
    out.warnings.push_back(partReachWarning(out.reach, options.band));
  }
}

/// The fast method; false (status kFailed, with the reasons so far) when it cannot give roots.
bool runFast(const CoupledProblem& problem, const PogoOptions& options,
             const StatusReasons& reasons, PogoResult& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.fast = solveFast(problem, options.band, options.fast);
  out.fast_seconds = secondsSince(t0);
  if (out.fast->status != FastStatus::kIllConditioned &&
      out.fast->status != FastStatus::kEigenFailed) {
    return true;
  }
  out.status = PogoStatus::kFailed;
  out.message = fmt::format("fast method: {}: {}", toString(out.fast->status), out.fast->message);
  if (!reasons.incomplete.empty()) out.message += "; " + joined(reasons.incomplete);
  return false;
}

/// The exact method from the fast eigenvalues, the extra starts kept for a count that finds
/// roots missing (its time includes the fast method's).
void runExact(const CoupledProblem& problem, const PogoOptions& options, PogoResult& out) {
  const auto t0 = std::chrono::steady_clock::now();
  // Newton steps with R' from the fit: one evaluation of the exact R per step (newton.h).
  out.exact = refineAndCount(
      fitGuides(out) ? withFittedNewtonDerivative(problem, out.fast->fit) : problem,
      out.fast->eigenvalues, out.fast->fit, options.band, options.refine, options.extra_starts);
  out.exact_seconds = secondsSince(t0) + out.fast_seconds;
}

void runDirect(const CoupledProblem& problem, const PogoOptions& options, PogoResult& out) {
  const auto t0 = std::chrono::steady_clock::now();
  out.direct = solveDirect(problem, options.band, options.direct);
  out.direct_seconds = secondsSince(t0);
}

/// The roots of the reported method.
std::vector<Root> reportedRoots(const CoupledProblem& problem, const PogoOptions& options,
                                const PogoResult& out) {
  switch (out.method) {
    case Method::kDirect:
      return out.direct->roots;
    case Method::kFast:
      return fastRoots(problem, *out.fast, options.band);
    default:
      return out.exact->roots;
  }
}

/// Names the roots by continuation from the feed poles the fit kept (rank > 0).
void nameRoots(const CoupledProblem& problem, const PogoOptions& options, PogoResult& out) {
  std::vector<Complex> feed_poles;
  const ImpedanceFit& fit = out.fast->fit;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k)
    if (fit.ranks[static_cast<std::size_t>(k)] > 0) feed_poles.push_back(fit.poles(k));
  // The walks to zero coupling on the fit (R' analytic); the names are the fit's poles'.
  nameByContinuation(namingProblem(problem, &*out.fast), feed_poles, options.band.omegaMax(),
                     out.roots);
}

void setStability(PogoResult& out) {
  for (const Root& r : out.roots) {
    if (r.kind == RootKind::kBand && !r.stable()) out.band_stable = false;
    if (r.growing()) out.stable = false;
  }
}

/// The exact method's completeness and convergence, or the fast method's fit.
void collectSolverReasons(PogoResult& out, StatusReasons& reasons) {
  if (out.method == Method::kExact) {
    const Completeness& c = out.exact->completeness;
    if (c.status == CompletenessStatus::kMismatch ||
        c.status == CompletenessStatus::kContourFailed ||
        c.status == CompletenessStatus::kPoleUnconfirmed) {
      reasons.incomplete.push_back(
          fmt::format("completeness: {} ({})", toString(c.status), c.message));
    } else if (c.cap_hit) {
      out.warnings.push_back(fmt::format("completeness: {}", c.message));
    }
    if (out.exact->not_converged > 0) {
      reasons.not_converged =
          fmt::format("{} band refinement(s) did not converge", out.exact->not_converged);
    }
  } else if (out.method == Method::kFast && out.fast->status != FastStatus::kOk) {
    reasons.not_converged = fmt::format("fast method: {}", out.fast->message);
  }
}

/// The direct method's capped starts, and (when it is the reported method) that it proves
/// no completeness.
void collectDirectReasons(const PogoOptions& options, PogoResult& out, StatusReasons& reasons) {
  if (out.direct && out.direct->capped) {
    out.warnings.push_back(
        fmt::format("the direct method's starts were capped at {} (the band needs {} at {:.4g} Hz "
                    "spacing; a start every {:.4g} Hz was used)",
                    options.direct.max_starts, out.direct->requested_starts,
                    options.direct.grid_spacing_hz, out.direct->spacing_hz));
    if (out.method == Method::kDirect) reasons.incomplete.push_back(out.warnings.back());
  }
  if (out.method == Method::kDirect) {
    out.warnings.push_back(
        "the direct method cannot prove completeness (it counts no roots and may miss some, "
        "e.g. a lightly damped root between its starts); use --method exact or all for a proof");
    reasons.incomplete.push_back(out.warnings.back());
  }
}

/// Status: kIncomplete for every reason found, else kNotConverged, else kOk.
void setStatus(const StatusReasons& reasons, PogoResult& out) {
  if (!reasons.incomplete.empty()) {
    out.status = PogoStatus::kIncomplete;
    out.message = joined(reasons.incomplete);
  } else if (!reasons.not_converged.empty()) {
    out.status = PogoStatus::kNotConverged;
    out.message = reasons.not_converged;
  }
}

/// Method all: each exact band root against the nearest fast eigenvalue and the first unused
/// direct root within kDirectMatchShare.
void compareMethods(PogoResult& out) {
  std::vector<Complex> direct_roots;
  for (const Root& r : out.direct->roots) direct_roots.push_back(r.s);
  std::vector<bool> direct_used(direct_roots.size(), false);
  for (const Root& r : out.exact->roots) {
    if (r.kind != RootKind::kBand) continue;
    Comparison c;
    c.exact = r.s;
    double best = std::numeric_limits<double>::infinity();
    for (const Complex& z : out.fast->eigenvalues) {
      if (std::abs(z - r.s) < best) {
        best = std::abs(z - r.s);
        c.fast = z;
      }
    }
    c.fast_vs_exact = best / std::abs(r.s);
    out.max_fast_vs_exact = std::max(out.max_fast_vs_exact, c.fast_vs_exact);
    for (std::size_t i = 0; i < direct_roots.size(); ++i) {
      const double d = std::abs(direct_roots[i] - r.s) / std::abs(r.s);
      if (d <= kDirectMatchShare && !direct_used[i]) {
        c.direct = direct_roots[i];
        c.direct_vs_exact = d;
        direct_used[i] = true;
        break;
      }
    }
    if (!c.direct) ++out.direct_missed;
    out.comparison.push_back(c);
  }
  out.direct_spurious = static_cast<int>(std::count(direct_used.begin(), direct_used.end(), false));
}

/// Fast and exact without direct: the largest distance of a band root to the fast eigenvalues.
void compareFastWithExact(PogoResult& out) {
  for (const Root& r : out.exact->roots) {
    if (r.kind != RootKind::kBand) continue;
    double best = std::numeric_limits<double>::infinity();
    for (const Complex& z : out.fast->eigenvalues) best = std::min(best, std::abs(z - r.s));
    out.max_fast_vs_exact = std::max(out.max_fast_vs_exact, best / std::abs(r.s));
  }
}

}  // namespace

PogoResult analyze(const CoupledProblem& problem, const PogoOptions& options, double feed_max_hz) {
  options.validate();
  PogoResult out;
  out.options = options;
  StatusReasons reasons;
  checkReach(problem, options, feed_max_hz, out, reasons);
  out.method = options.method == Method::kAll ? Method::kExact : options.method;
  const SolverSet solvers = solversOf(options.method);
  if (solvers.fast && !runFast(problem, options, reasons, out)) return out;
  if (solvers.exact) runExact(problem, options, out);
  if (solvers.direct) runDirect(problem, options, out);
  out.roots = reportedRoots(problem, options, out);
  if (out.fast && options.name_roots) nameRoots(problem, options, out);
  out.margins.assign(out.roots.size(), std::nullopt);
  if (options.margins != MarginScope::kNone)
    addMargins(problem, options.band.omegaMax(), options.margins, out);
  setStability(out);
  collectSolverReasons(out, reasons);
  collectDirectReasons(options, out, reasons);
  setStatus(reasons, out);
  if (options.method == Method::kAll) {
    compareMethods(out);
  } else if (out.fast && out.exact && !out.fast->continued) {
    compareFastWithExact(out);
  }
  return out;
}

std::vector<Root> PogoResult::growingRoots() const {
  std::vector<Root> growing;
  for (const Root& r : roots) {
    if (r.growing()) growing.push_back(r);
  }
  return growing;
}

std::string PogoResult::briefReport() const {
  return fmt::format(
      "pogo {}: {} band root(s) in {}-{} Hz, {}, status {}{}", toString(method), bandRootCount(),
      options.band.fmin_hz, options.band.fmax_hz,
      stable ? "stable" : (band_stable ? "UNSTABLE (growing roots outside the band)" : "UNSTABLE"),
      toString(status), message.empty() ? "" : " (" + message + ")");
}

std::string PogoResult::fullReport() const {
  std::ostringstream os;
  os << briefReport() << "\n";
  if (fast) os << "  " << fast->briefReport() << "\n";
  if (exact) {
    const Completeness& c = exact->completeness;
    os << fmt::format(
        "  exact: completeness {}: argument principle W = {}, poles of R inside P = {}, "
        "count Z = W + P = {}, found {}, recovered by search {}, max band residual {:.2e}\n",
        toString(c.status), c.winding, c.poles_inside, c.count, c.found, c.recovered,
        exact->max_band_residual);
  }
  if (direct) {
    os << fmt::format("  direct: {} starts, {} converged, {} distinct band roots\n", direct->starts,
                      direct->converged_starts, direct->roots.size());
  }
  if (!comparison.empty()) {
    os << fmt::format(
        "  direct missed {}, direct roots not in exact {}, max |fast-exact|/|exact| {:.3e}\n",
        direct_missed, direct_spurious, max_fast_vs_exact);
  }
  return os.str();
}

}  // namespace lvstab::pogo
