// lvstab pogo — a POGO stability analysis: one or all of the direct, fast and exact methods
// on a coupled problem, classified roots and the verdict for the band.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/direct_method.h"
#include "lvstab/pogo/exact_method.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/margins.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

enum class Method { kDirect, kFast, kExact, kAll };
const char* toString(Method method);
/// "direct", "fast", "exact", "all"; throws InputError otherwise.
Method methodFromString(const std::string& name);

/// The roots that get gain, phase and damping margins (margins.h).
enum class MarginScope {
  kNone,  ///< none
  kBand,  ///< the band roots and every growing oscillatory root (those that decide stability)
  kAll,   ///< every converged oscillatory root found, in the band and outside it
};
const char* toString(MarginScope scope);
/// "none", "band", "all"; throws InputError otherwise.
MarginScope marginScopeFromString(const std::string& name);

struct PogoOptions {
  Method method = Method::kExact;
  Band band;
  FastOptions fast;
  RefineOptions refine;
  DirectOptions direct;
  /// Exact method: more Newton starts (e.g. the roots of the previous time of a sweep), tried
  /// first when the argument-principle count finds band roots the fast eigenvalues missed
  /// (before the search grid; refineAndCount's search_first). A count that matches needs
  /// none of them: they cost nothing then.
  std::vector<Complex> extra_starts;
  bool name_roots = true;  ///< name the band roots by continuation to zero coupling
  /// The roots whose gain, phase and damping margins (margins.h) are computed.
  MarginScope margins = MarginScope::kBand;
  void validate() const;
};

enum class PogoStatus {
  kOk,  ///< every band root converged; (exact) the count proves completeness
  /// Not a proof (PogoResult::message says why): the exact count does not match or a cap
  /// was hit; the band exceeds what the model resolves (ModelReach); the direct method
  /// alone (it cannot prove completeness) or its starts were capped.
  kIncomplete,
  kNotConverged,  ///< some band roots did not converge / fast fit below tolerance
  kFailed,        ///< the method could not run (see message)
};
const char* toString(PogoStatus status);
/// The shared status (lvstab/core/status.h) of a POGO status and its message.
Status toStatus(PogoStatus status, const std::string& message);

/// One line of the paper's Table 1: a direct root and the nearest fast (and exact) root.
struct Comparison {
  Complex exact;
  std::optional<Complex> direct;  ///< nullopt: the direct method missed it
  Complex fast;
  double fast_vs_exact = 0.0;    ///< |fast - exact| / |exact|
  double direct_vs_exact = 0.0;  ///< when found
};

/// What the model resolves: the highest frequencies of its structure and feed system. A band
/// above both (fmax_hz > resolvedHz()) asks about dynamics the model does not have: the
/// analysis warns, naming both, and its status is kIncomplete.
struct ModelReach {
  /// Highest natural frequency of the structure, sqrt(lambda_max(K, M)) / 2 pi; NaN when it
  /// could not be computed (then the band is not checked).
  double structure_max_hz = std::numeric_limits<double>::quiet_NaN();
  /// Highest damped frequency of the propulsion-only modes (the poles of R) of a lumped feed
  /// system; infinity when the feed system has no highest mode (a distributed line, a
  /// chamber delay, a measured element) or it is not known.
  double feed_max_hz = std::numeric_limits<double>::infinity();
  [[nodiscard]] double resolvedHz() const;
  /// False when the band's fmax is above resolvedHz().
  [[nodiscard]] bool resolves(const Band& band) const;
  /// False when the band's fmax is above either part's highest frequency: the structure's
  /// (whatever the feed system resolves — a distributed line resolves every frequency, the
  /// structure does not) or a lumped feed system's. The analysis then warns (status unchanged).
  [[nodiscard]] bool resolvesEveryPart(const Band& band) const;
};

struct PogoResult {
  PogoOptions options;
  Method method = Method::kExact;  ///< the method whose roots are `roots`
  std::vector<Root> roots;         ///< Im s >= 0, band roots first
  /// One per root of `roots`: the margins of the roots PogoOptions::margins selects
  /// (nullopt for the others).
  std::vector<std::optional<RootMargins>> margins;
  /// No root found grows: every root with Re s > 0 (in the band, outside it, real, or
  /// near zero beyond Band::nearZeroRadius()) makes this false.
  bool stable = true;
  bool band_stable = true;  ///< every band root has Re s <= 0 (the band alone)
  PogoStatus status = PogoStatus::kOk;
  std::string message;
  /// Warnings for the user (also in `message` when they set the status): the band beyond the
  /// model, the direct method's missing proof, caps hit.
  std::vector<std::string> warnings;
  ModelReach reach;
  std::optional<FastResult> fast;
  std::optional<ExactResult> exact;
  std::optional<DirectResult> direct;
  std::vector<Comparison> comparison;  ///< method all: one per exact band root
  int direct_missed = 0;
  int direct_spurious = 0;
  double max_fast_vs_exact = 0.0;  ///< over band roots (exact, all)
  double fast_seconds = 0.0, exact_seconds = 0.0, direct_seconds = 0.0;

  [[nodiscard]] int bandRootCount() const;
  /// The growing roots (Root::growing()), in the order of `roots`.
  [[nodiscard]] std::vector<Root> growingRoots() const;
  /// The shared status of the analysis (toStatus(status, message); the direct method alone
  /// is incomplete: it cannot prove completeness).
  [[nodiscard]] Status outcome() const;
  [[nodiscard]] std::string briefReport() const;
  [[nodiscard]] std::string fullReport() const;
};

/// The structure's part of the reach: the largest eigenvalue of the pencil (K, M) (dense
/// for n <= 600, else a capped power iteration, a lower bound within about 1 %).
double highestStructuralFrequencyHz(const CoupledProblem& problem);

/// Runs the analysis (options validated first: InputError naming the option). The reach of
/// the model is the structure's (highestStructuralFrequencyHz) and `feed_max_hz` (see
/// ModelReach; model::Vehicle callers pass pogo::feedSystemMaxFrequencyHz(feed)).
PogoResult analyze(const CoupledProblem& problem, const PogoOptions& options,
                   double feed_max_hz = std::numeric_limits<double>::infinity());

}  // namespace lvstab::pogo
