#include "lvstab/fit/order_selection.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"

namespace lvstab::fit {

namespace {

/// Sorts poles into the RationalModel layout (pairs consecutive, Im > 0 first).
VectorXcd arrange(const std::vector<Complex>& units) {
  std::vector<Complex> sorted = units;
  std::sort(sorted.begin(), sorted.end(), [](const Complex& x, const Complex& y) {
    if (x.imag() != y.imag()) return x.imag() < y.imag();
    return std::abs(x.real()) < std::abs(y.real());
  });
  Eigen::Index count = 0;
  for (const Complex& a : sorted) count += a.imag() > 0.0 ? 2 : 1;
  VectorXcd poles(count);
  Eigen::Index n = 0;
  for (const Complex& a : sorted) {
    poles[n++] = a;
    if (a.imag() > 0.0) poles[n++] = std::conj(a);
  }
  return poles;
}

/// Real poles and the Im > 0 member of each pair.
std::vector<Complex> units(const VectorXcd& poles) {
  std::vector<Complex> out;
  for (Eigen::Index n = 0; n < poles.size(); ++n) {
    if (poles[n].imag() >= 0.0) out.push_back(poles[n]);
  }
  return out;
}

std::string describe(Complex a) {
  if (a.imag() == 0.0) return fmt::format("the real pole {:.6g} rad/s", a.real());
  return fmt::format("the pair {:.6g} +/- {:.6g}j rad/s ({:.6g} Hz)", a.real(), a.imag(),
                     hzFromRadPerSecond(a.imag()));
}

}  // namespace

void OrderSelectionOptions::validate() const {
  const auto fail = [](const std::string& what) {
    throw InputError("OrderSelectionOptions." + what);
  };
  if (!(target_relative_rms_error > 0.0 && target_relative_rms_error < 1.0)) {
    fail(fmt::format("target_relative_rms_error: expected a value in (0, 1), found {}",
                     target_relative_rms_error));
  }
  if (initial_order < 1) fail(fmt::format("initial_order: expected >= 1, found {}", initial_order));
  if (growth_iterations < 0) {
    fail(fmt::format("growth_iterations: expected >= 0 (0: no cap), found {}", growth_iterations));
  }
  if (given_poles_iterations < 0) {
    fail(fmt::format("given_poles_iterations: expected >= 0 (0: growth_iterations), found {}",
                     given_poles_iterations));
  }
  if (max_order < initial_order) {
    fail(fmt::format("max_order: expected >= initial_order ({}), found {}", initial_order,
                     max_order));
  }
  if (fit.initial_poles.size() > 0 && fit.initial_poles.size() != initial_order) {
    fail(fmt::format("fit.initial_poles: expected initial_order = {} poles, found {}",
                     initial_order, fit.initial_poles.size()));
  }
  VectorFitOptions probe = fit;
  probe.order = initial_order;
  probe.validate();
}

namespace {

/// An error peak counts for growth when it is at least this fraction of the largest one.
constexpr double kPeakFraction = 0.05;
/// At most this many times the current number of pairs is added in one growth step.
constexpr int kMaxGrowthFactor = 3;
/// Lag-1 correlation (over frequency) of the misfit below this: the misfit looks like
/// noise, not like a missing resonance (which is smooth over its samples).
constexpr double kWhiteMisfitCorrelation = 0.3;
/// A step that lowers the error by less than this fraction did not improve it.
constexpr double kMinImprovement = 0.1;
/// An error peak within this fraction of a pole's frequency is that pole, not a missing one.
constexpr double kNearPoleFraction = 0.03;
/// Iteration cap of the trials of smaller orders (bisection, pruning), at most growth_iterations.
constexpr int kTrialIterations = 1;
/// A trial whose residues-only error is above this many times its goal is not relocated.
constexpr double kHopelessFactor = 10.0;
/// Orders whose error is within this factor of the best error are at the noise floor.
constexpr double kFloorMargin = 1.1;

/// The search starts from given poles of a nearby converged fit
/// (OrderSelectionOptions::given_poles_iterations).
bool warmStart(const OrderSelectionOptions& options) {
  return options.fit.initial_poles.size() > 0 && options.growth_iterations > 0 &&
         options.given_poles_iterations > 0;
}

struct Tried {
  int order = 0;
  double error = 0.0;
};

/// Pruning order: the units (real poles, Im > 0 members of pairs) of a model sorted from the
/// least significant (peak of the term max |C| / |Re a|) up, with that peak.
std::vector<std::pair<Complex, double>> bySignificance(const RationalModel& model) {
  std::vector<std::pair<Complex, double>> out;
  for (Eigen::Index n = 0; n < model.order(); ++n) {
    const Complex a = model.poles[n];
    if (a.imag() < 0.0) continue;
    const double peak = model.residues[static_cast<std::size_t>(n)].cwiseAbs().maxCoeff() /
                        std::max(std::abs(a.real()), 1e-300);
    out.emplace_back(a, peak);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& x, const auto& y) { return x.second < y.second; });
  return out;
}

/// The model's poles without its least significant units, down to at most `order` poles.
VectorXcd prunedTo(const RationalModel& model, int order) {
  std::vector<std::pair<Complex, double>> ranked = bySignificance(model);
  Eigen::Index count = model.order();
  std::size_t first = 0;
  while (count > order && first < ranked.size()) {
    count -= ranked[first].first.imag() > 0.0 ? 2 : 1;
    ++first;
  }
  std::vector<Complex> kept;
  for (std::size_t i = first; i < ranked.size(); ++i) kept.push_back(ranked[i].first);
  return arrange(kept);
}

}  // namespace

namespace {

/// The misfit per sample (weighted as fitted) of the worst entry, or of the whole matrix, and
/// its lag-1 correlation over frequency.
struct Misfit {
  VectorXd value;
  double correlation = 1.0;
};

/// The order search of selectOrder, stage by stage (see the header): grow(), then bisect()
/// (and, at a noise floor, floorResult()), or missedResult(), or prune() and metResult().
class OrderSearch {
 public:
  OrderSearch(const FrequencyResponse& data, const OrderSelectionOptions& options)
      : data_(data),
        options_(options),
        k_(data.sampleCount()),
        target_(options.target_relative_rms_error),
        omega_(data.omegaRadPerSecond()),
        worst_entry_(options.measure == ErrorMeasure::kWorstEntryRelativeRms),
        cap_(options.growth_iterations),
        trial_cap_(cap_ > 0 ? std::min(cap_, kTrialIterations) : 0),
        warm_(warmStart(options)),
        first_cap_(warm_ ? options.given_poles_iterations : cap_) {
    max_order_ = options.max_order;
    while (max_order_ > 1 && minimumSampleCount(max_order_, options.fit.asymptote) > k_)
      --max_order_;
    if (minimumSampleCount(options.initial_order, options.fit.asymptote) > k_) {
      throw InputError(fmt::format(
          "order selection: initial_order {} needs at least {} frequency samples, found {}",
          options.initial_order, minimumSampleCount(options.initial_order, options.fit.asymptote),
          k_));
    }
    sample_norm_.resize(k_);
    for (Eigen::Index i = 0; i < k_; ++i) sample_norm_[i] = data.samples.row(i).norm();
    rms_norm_ = data.samples.norm() / std::sqrt(static_cast<double>(k_));
  }

  OrderSelectionResult search() {
    grow();
    bisect();
    if (at_floor_) return floorResult();
    if (!meets(current_)) return missedResult();
    prune();
    return metResult();
  }

 private:
  [[nodiscard]] const char* measureName() const {
    return worst_entry_ ? "worst-entry relative RMS error" : "relative RMS error";
  }

  [[nodiscard]] double measured(const VectorFitResult& r) const {
    return r.summary.entry_relative_rms_error.size() == 0
               ? std::numeric_limits<double>::infinity()
               : (worst_entry_ ? r.summary.entry_relative_rms_error.maxCoeff()
                               : r.summary.relative_rms_error);
  }

  [[nodiscard]] bool meets(const VectorFitResult& r) const {
    return measured(r) <= target_ && r.summary.status != VectorFitStatus::kIllConditioned;
  }

  /// At a noise floor: within kFloorMargin of the floor's error; otherwise meets the target.
  [[nodiscard]] bool good(const VectorFitResult& r) const {
    return at_floor_ ? measured(r) <= kFloorMargin * floor_error_ : meets(r);
  }

  /// One fit of the search, recorded as a step.
  VectorFitResult run(int order, const VectorXcd& initial, const std::string& action,
                      int max_iterations, bool residues_only = false) {
    VectorFitOptions fo = options_.fit;
    fo.order = order;
    fo.initial_poles = initial;
    if (max_iterations > 0) fo.max_iterations = std::min(fo.max_iterations, max_iterations);
    // The fit's own target (early stop, status) on the search's measure.
    fo.target_relative_rms_error = target_;
    fo.target_measure = options_.measure;
    const auto t0 = std::chrono::steady_clock::now();
    VectorFitResult r = residues_only ? fitResidues(data_, fo) : vectorFit(data_, fo);
    OrderSelectionStep step;
    step.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    step.order = order;
    step.relative_rms_error = r.summary.relative_rms_error;
    step.measured_error = measured(r);
    step.status = r.summary.status;
    step.iterations = r.summary.iterations;
    step.action = action;
    out_.steps.push_back(step);
    tried_.push_back({order, step.measured_error});
    return r;
  }

  [[nodiscard]] Misfit misfit(const VectorFitResult& r) const {
    const MatrixXcd diff = evaluateAtSamples(r.model, data_.s) - data_.samples;
    Eigen::Index entry = 0;
    if (worst_entry_) r.summary.entry_relative_rms_error.maxCoeff(&entry);
    const bool relative = options_.fit.weighting == Weighting::kInverseMagnitude;
    Misfit m;
    m.value.resize(k_);
    for (Eigen::Index i = 0; i < k_; ++i) {
      if (worst_entry_) {
        const double scale = std::abs(data_.samples(i, entry));
        m.value[i] = std::abs(diff(i, entry)) / (relative && scale > 0.0 ? scale : 1.0);
      } else {
        m.value[i] =
            diff.row(i).norm() / (relative && sample_norm_[i] > 0.0 ? sample_norm_[i] : 1.0);
      }
    }
    double lag = 0.0;
    const double total = diff.squaredNorm();
    for (Eigen::Index i = 0; i + 1 < k_; ++i) {
      lag += (diff.row(i).conjugate().cwiseProduct(diff.row(i + 1))).sum().real();
    }
    m.correlation = total > 0.0 ? lag / total : 0.0;
    return m;
  }

  /// The frequencies (rad/s) of the significant local maxima of the misfit, largest first.
  [[nodiscard]] std::vector<double> peaks(const Misfit& m) const {
    std::vector<std::pair<double, Eigen::Index>> found;
    const double largest = m.value.maxCoeff();
    for (Eigen::Index i = 0; i < k_; ++i) {
      const bool left = i == 0 || m.value[i] > m.value[i - 1];
      const bool right = i + 1 == k_ || m.value[i] >= m.value[i + 1];
      if (left && right && m.value[i] >= kPeakFraction * largest) found.emplace_back(m.value[i], i);
    }
    std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x > y; });
    std::vector<double> beta;
    for (const auto& p : found) {
      double b = omega_[p.second];
      if (!(b > 0.0)) b = k_ > 1 ? omega_[1] : 1.0;
      beta.push_back(b);
    }
    return beta;
  }

  /// A capped fit continued to convergence (see OrderSelectionOptions::growth_iterations).
  void finish(VectorFitResult& fit) {
    // The first fit from given poles met the target and no fit was tried since: kept.
    if (final_steps_ > 0 && out_.steps.size() == final_steps_) return;
    const int fit_order = static_cast<int>(fit.model.order());
    if (cap_ > 0 && fit.summary.status == VectorFitStatus::kMaxIterations &&
        fit.summary.iterations >= std::min(cap_, first_cap_)) {
      const VectorFitResult continued =
          run(fit_order, fit.model.poles, "continued to convergence", 0);
      // Relocation does not lower the error monotonically: a capped fit that meets the target
      // is kept when continuing it loses the target.
      if (meets(continued) || !meets(fit)) fit = continued;
    }
  }

  /// A trial of a smaller order from a larger fit's poles: first the residues of those poles
  /// alone (one least-squares solve); relocated (trial_cap iterations) only when that misses
  /// the goal by less than kHopelessFactor.
  VectorFitResult trialFit(int trial_order, const VectorXcd& start, const std::string& action,
                           double goal) {
    VectorFitResult r = run(trial_order, start, action + " (residues only)", 0, true);
    if (good(r) || measured(r) > kHopelessFactor * goal) return r;
    return run(trial_order, start, action, trial_cap_);
  }

  /// How many pairs one growth step adds, and where (rad/s, in order of use).
  struct Growth {
    int add = 1;
    std::vector<double> beta;
  };

  [[nodiscard]] Growth growthStep(const Misfit& m, bool white,
                                  const std::vector<Complex>& units_now) const {
    Growth g;
    std::vector<double> beta = peaks(m);
    // Far from the target: a pair at each significant error peak (at most kMaxGrowthFactor
    // times the pairs there are); near a noise floor (white misfit): one pair, to confirm.
    const int pairs_now = std::max(1, order_ / 2);
    // Without pruning the search cannot come back down from an overshoot: one pair per step.
    int add = white || !options_.prune
                  ? 1
                  : std::min(static_cast<int>(beta.size()), kMaxGrowthFactor * pairs_now);
    add = std::max(1, std::min(add, (max_order_ - order_) / 2));
    // A peak at the frequency of a pole the fit has already is that pole still moving
    // (a capped fit); one more there is rarely needed, so those peaks come last.
    std::vector<double> away;
    std::vector<double> near;
    for (const double b : beta) {
      bool close = false;
      for (const Complex& a : units_now)
        close = close || std::abs(a.imag() - b) < kNearPoleFraction * b;
      (close ? near : away).push_back(b);
    }
    if (!away.empty() && static_cast<int>(away.size()) < add) add = static_cast<int>(away.size());
    g.beta = away;
    g.beta.insert(g.beta.end(), near.begin(), near.end());
    if (g.beta.empty()) g.beta.push_back(omega_[k_ - 1]);
    g.add = add;
    return g;
  }

  /// After a growth step with a white misfit: when the order two below does as well (its
  /// residues alone), the error had already stopped improving there.
  bool floorBelow() {
    const VectorXcd start_below = prunedTo(current_.model, order_ - 2);
    const int below = static_cast<int>(start_below.size());
    const int known_to_miss = static_cast<int>(failed_below_->model.order());
    if (below <= known_to_miss || misfit(current_).correlation >= kWhiteMisfitCorrelation)
      return false;
    const VectorFitResult down =
        run(below, start_below,
            fmt::format("noise check: order {} without the least significant poles "
                        "(residues only)",
                        below),
            0, true);
    return measured(down) <= kFloorMargin * measured(current_);
  }

  /// The first fit: from given poles with given_poles_iterations, capped there; when it meets
  /// the target it is the search's fit as it is (finish() does not continue it).
  void firstFit() {
    const VectorXcd& given = options_.fit.initial_poles;
    if (warm_ && options_.given_poles_residues_first) {
      // Given poles that meet the target as they are (a sweep's time whose R did not move):
      // their residues alone are the fit, no relocation.
      VectorFitResult kept =
          run(options_.initial_order, given, "given initial poles (residues only)", 0, true);
      if (meets(kept)) {
        current_ = std::move(kept);
        final_steps_ = out_.steps.size();
        return;
      }
    }
    current_ = run(options_.initial_order, given,
                   given.size() > 0 ? "given initial poles" : "initial poles", first_cap_);
    if (!(warm_ && meets(current_))) return;
    final_steps_ = out_.steps.size();
    if (current_.summary.status == VectorFitStatus::kMaxIterations) {
      current_.summary.status = VectorFitStatus::kConverged;
      current_.summary.message = fmt::format(
          "converged: the {} {:.3e} meets the target {:.1e} after {} relocation(s) of the given "
          "poles (given_poles_iterations)",
          measureName(), measured(current_), target_, current_.summary.iterations);
    }
  }

  /// Growth: from initial_order, pairs at the error peaks until the target is met, max_order
  /// is reached or the noise floor is found. With growth_iterations the fits on the way are
  /// capped (their poles only seed the next order); the chosen one is then run to convergence.
  void grow() {
    firstFit();
    order_ = options_.initial_order;
    best_ = current_;
    while (!meets(current_) && order_ + 2 <= max_order_) {
      const Misfit m = misfit(current_);
      const bool white = m.correlation < kWhiteMisfitCorrelation;
      std::vector<Complex> u = units(current_.model.poles);
      const Growth g = growthStep(m, white, u);
      std::string where;
      for (int p = 0; p < g.add; ++p) {
        const double b = g.beta[static_cast<std::size_t>(p) % g.beta.size()];
        u.emplace_back(-options_.fit.initial_damping * b, b);
        where += fmt::format("{}{:.6g}", p == 0 ? "" : ", ", hzFromRadPerSecond(b));
      }
      failed_below_ = current_;
      order_ += 2 * g.add;
      current_ = run(order_, arrange(u),
                     g.add == 1 ? fmt::format("added a pair at {} Hz (largest error)", where)
                                : fmt::format("added a pair at each of the {} largest error "
                                              "peaks ({} Hz)",
                                              g.add, where),
                     cap_);
      const bool improved = measured(current_) < (1.0 - kMinImprovement) * measured(best_);
      if (measured(current_) < measured(best_)) best_ = current_;
      if (meets(current_)) break;
      // Noise floor: a white misfit that one more pair does not lower, or that the order two
      // below fits as well.
      if ((white && !improved) || floorBelow()) {
        at_floor_ = true;
        break;
      }
    }
    floor_error_ = measured(best_);
  }

  /// First the significance gap: drop every unit whose term peaks below the target (of the
  /// RMS response) at once. When that still meets the target, the units left are all
  /// significant and pruning (one unit at a time) takes it from there.
  void dropNegligible() {
    const std::vector<std::pair<Complex, double>> ranked = bySignificance(current_.model);
    int negligible_order = static_cast<int>(current_.model.order());
    for (const auto& unit : ranked)
      if (unit.second < target_ * rms_norm_) negligible_order -= unit.first.imag() > 0.0 ? 2 : 1;
    const int hi = static_cast<int>(current_.model.order());
    if (!(negligible_order > lo_ && negligible_order < hi)) return;
    VectorFitResult trial =
        trialFit(negligible_order, prunedTo(current_.model, negligible_order),
                 fmt::format("removed the {} poles whose terms peak below the target",
                             hi - negligible_order),
                 target_);
    if (good(trial)) {
      current_ = std::move(trial);
      lo_ = static_cast<int>(current_.model.order()) - 2;
    } else {
      failed_smaller_ = fmt::format("order {} (negligible poles removed) gave {:.3e}",
                                    negligible_order, measured(trial));
      lo_ = negligible_order;
    }
  }

  /// Bisection between the largest order known to miss the target and the smallest known to
  /// meet it (or, at a noise floor, to be at the floor): the trial starts from the larger
  /// fit's poles without its least significant ones.
  void bisect() {
    lo_ = failed_below_ ? static_cast<int>(failed_below_->model.order()) : 0;
    if (at_floor_) current_ = best_;
    // Without a smaller order known to miss (the initial order met the target) only pruning
    // looks below.
    if (!((failed_below_ || at_floor_) && good(current_) && (options_.prune || at_floor_))) return;
    if (!at_floor_) dropNegligible();
    if (at_floor_) {
      // Largest tried order below the best one whose error is above the floor band.
      lo_ = 0;
      for (const Tried& t : tried_)
        if (t.order < current_.model.order() && !(t.error <= kFloorMargin * floor_error_))
          lo_ = std::max(lo_, t.order);
    }
    while (static_cast<int>(current_.model.order()) - lo_ > 2) {
      const int hi = static_cast<int>(current_.model.order());
      const int mid = lo_ + (hi - lo_) / 2;
      const VectorXcd start = prunedTo(current_.model, mid);
      const int trial_order = static_cast<int>(start.size());
      if (trial_order <= lo_ || trial_order >= hi) break;
      VectorFitResult trial = trialFit(
          trial_order, start,
          fmt::format("bisection: order {} from the {} poles without the least significant",
                      trial_order, hi),
          at_floor_ ? kFloorMargin * floor_error_ : target_);
      if (good(trial)) {
        current_ = std::move(trial);
      } else {
        failed_smaller_ =
            fmt::format("order {} (bisection) gave {:.3e}", trial_order, measured(trial));
        lo_ = trial_order;
      }
    }
  }

  /// Pruning, one unit at a time, while the smaller model meets the target (down to the order
  /// the bisection already found to miss it).
  void prune() {
    if (!options_.prune) return;
    while (current_.model.order() > 1) {
      const std::vector<std::pair<Complex, double>> ranked = bySignificance(current_.model);
      if (ranked.size() < 2) break;
      const Complex least = ranked.front().first;
      std::vector<Complex> smaller;
      for (std::size_t i = 1; i < ranked.size(); ++i) smaller.push_back(ranked[i].first);
      const VectorXcd poles = arrange(smaller);
      const int smaller_order = static_cast<int>(poles.size());
      if (smaller_order <= lo_ && !failed_smaller_.empty()) break;
      const VectorFitResult trial =
          trialFit(smaller_order, poles,
                   fmt::format("removed {} (least significant, peak {:.2e} of the RMS response)",
                               describe(least), ranked.front().second / rms_norm_),
                   target_);
      if (!meets(trial)) {
        failed_smaller_ = fmt::format("order {} (without {}) gave {:.3e}", smaller_order,
                                      describe(least), measured(trial));
        break;
      }
      current_ = trial;
    }
  }

  OrderSelectionResult floorResult() {
    finish(current_);
    out_.fit = current_;
    out_.order = static_cast<int>(out_.fit.model.order());
    out_.target_reached = meets(out_.fit);
    out_.noise_floor = true;
    out_.noise_floor_order = out_.order;
    out_.noise_floor_error = measured(out_.fit);
    int highest = 0;
    for (const Tried& t : tried_) highest = std::max(highest, t.order);
    if (out_.fit.summary.usable() && !out_.target_reached) {
      out_.fit.summary.status = VectorFitStatus::kToleranceNotReached;
    }
    out_.reason = fmt::format(
        "noise floor: the {} stopped improving at order {} ({:.3e}; up to order {} it stayed "
        "within {:.0f} % of the best, {:.3e}, and the misfit is white like noise), so the target "
        "{:.1e} is out of reach",
        measureName(), out_.order, out_.noise_floor_error, highest, 100.0 * (kFloorMargin - 1.0),
        floor_error_, target_);
    if (out_.fit.summary.status == VectorFitStatus::kToleranceNotReached)
      out_.fit.summary.message += "; " + out_.reason;
    return out_;
  }

  OrderSelectionResult missedResult() {
    finish(current_);
    if (measured(current_) < measured(best_)) best_ = current_;
    out_.fit = measured(best_) < measured(current_) ? best_ : current_;
    out_.order = static_cast<int>(out_.fit.model.order());
    out_.target_reached = false;
    if (out_.fit.summary.status == VectorFitStatus::kConverged) {
      out_.fit.summary.status = VectorFitStatus::kToleranceNotReached;
      out_.fit.summary.message +=
          fmt::format("; the {} {:.3e} is above the target {:.1e}",
                      worst_entry_ ? "worst entry's relative RMS error" : "relative RMS error",
                      measured(out_.fit), target_);
    }
    out_.reason = fmt::format(
        "target {:.1e} not reached up to order {} (max_order {}{}); the best fit, order {}, has "
        "a {} of {:.3e}",
        target_, order_, options_.max_order,
        max_order_ < options_.max_order ? fmt::format(", {} allowed by the samples", max_order_)
                                        : "",
        out_.order, measureName(), measured(out_.fit));
    return out_;
  }

  OrderSelectionResult metResult() {
    finish(current_);
    out_.fit = current_;
    out_.order = static_cast<int>(current_.model.order());
    out_.target_reached = true;
    out_.reason = fmt::format(
        "order {} meets the target {:.1e} ({} {:.3e}){}", out_.order, target_, measureName(),
        measured(current_),
        failed_smaller_.empty()
            ? (out_.order == options_.initial_order ? std::string("; it is the initial order")
                                                    : std::string())
            : "; the next smaller model, " + failed_smaller_ + ", does not");
    return out_;
  }

  const FrequencyResponse& data_;
  const OrderSelectionOptions& options_;
  const Eigen::Index k_;
  const double target_;
  const VectorXd omega_;
  const bool worst_entry_;
  const int cap_;
  /// Trials below an order that meets the target start from its poles: a smaller order that
  /// can meet it does so within a few iterations.
  const int trial_cap_;
  /// Given poles of a nearby converged fit: the first fit relocates them at most first_cap_
  /// times (given_poles_iterations).
  const bool warm_;
  const int first_cap_;
  /// > 0: the steps after a warm first fit that met the target (see firstFit()).
  std::size_t final_steps_ = 0;
  int max_order_ = 0;
  VectorXd sample_norm_;
  double rms_norm_ = 0.0;

  OrderSelectionResult out_;
  std::vector<Tried> tried_;
  VectorFitResult current_;
  VectorFitResult best_;
  std::optional<VectorFitResult> failed_below_;  ///< the largest order known to miss the target
  int order_ = 0;
  bool at_floor_ = false;
  double floor_error_ = 0.0;
  int lo_ = 0;
  std::string failed_smaller_;
};

}  // namespace

OrderSelectionResult selectOrder(const FrequencyResponse& data,
                                 const OrderSelectionOptions& options) {
  data.validate();
  options.validate();
  OrderSearch search(data, options);
  return search.search();
}

std::string OrderSelectionResult::briefReport() const {
  return fmt::format("order selection: order {}, relative RMS error {:.3e}, target {}", order,
                     fit.summary.relative_rms_error, target_reached ? "reached" : "NOT reached");
}

std::string OrderSelectionResult::fullReport() const {
  std::ostringstream o;
  o << briefReport() << "\n  " << reason << "\n";
  for (const OrderSelectionStep& s : steps) {
    o << fmt::format(
        "  order {:3d}: relative RMS error {:.3e} (measured {:.3e}), {} ({} "
        "iterations, {:.3g} s): {}\n",
        s.order, s.relative_rms_error, s.measured_error, toString(s.status), s.iterations,
        s.seconds, s.action);
  }
  return o.str();
}

}  // namespace lvstab::fit
