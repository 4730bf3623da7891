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

OrderSelectionResult selectOrder(const FrequencyResponse& data,
                                 const OrderSelectionOptions& options) {
  data.validate();
  options.validate();
  const Eigen::Index k = data.sampleCount();
  int max_order = options.max_order;
  while (max_order > 1 && minimumSampleCount(max_order, options.fit.asymptote) > k) --max_order;
  if (minimumSampleCount(options.initial_order, options.fit.asymptote) > k) {
    throw InputError(fmt::format(
        "order selection: initial_order {} needs at least {} frequency samples, found {}",
        options.initial_order, minimumSampleCount(options.initial_order, options.fit.asymptote),
        k));
  }
  const double target = options.target_relative_rms_error;
  const VectorXd omega = data.omegaRadPerSecond();
  VectorXd sample_norm(k);
  for (Eigen::Index i = 0; i < k; ++i) sample_norm[i] = data.samples.row(i).norm();
  const double rms_norm = data.samples.norm() / std::sqrt(static_cast<double>(k));

  OrderSelectionResult out;
  const bool worst_entry = options.measure == ErrorMeasure::kWorstEntryRelativeRms;
  const char* measure_name = worst_entry ? "worst-entry relative RMS error" : "relative RMS error";
  const auto measured = [&](const VectorFitResult& r) {
    return r.summary.entry_relative_rms_error.size() == 0
               ? std::numeric_limits<double>::infinity()
               : (worst_entry ? r.summary.entry_relative_rms_error.maxCoeff()
                              : r.summary.relative_rms_error);
  };
  std::vector<Tried> tried;
  const auto run = [&](int order, const VectorXcd& initial, const std::string& action,
                       int max_iterations, bool residues_only = false) {
    VectorFitOptions fo = options.fit;
    fo.order = order;
    fo.initial_poles = initial;
    if (max_iterations > 0) fo.max_iterations = std::min(fo.max_iterations, max_iterations);
    // The fit's own target (early stop, status) on the search's measure.
    fo.target_relative_rms_error = target;
    fo.target_measure = options.measure;
    const auto t0 = std::chrono::steady_clock::now();
    VectorFitResult r = residues_only ? fitResidues(data, fo) : vectorFit(data, fo);
    OrderSelectionStep step;
    step.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    step.order = order;
    step.relative_rms_error = r.summary.relative_rms_error;
    step.measured_error = measured(r);
    step.status = r.summary.status;
    step.iterations = r.summary.iterations;
    step.action = action;
    out.steps.push_back(step);
    tried.push_back({order, step.measured_error});
    return r;
  };
  const auto meets = [&](const VectorFitResult& r) {
    return measured(r) <= target && r.summary.status != VectorFitStatus::kIllConditioned;
  };
  // The misfit per sample (weighted as fitted) of the worst entry, or of the whole matrix,
  // and its lag-1 correlation over frequency.
  struct Misfit {
    VectorXd value;
    double correlation = 1.0;
  };
  const auto misfit = [&](const VectorFitResult& r) {
    const MatrixXcd diff = evaluateAtSamples(r.model, data.s) - data.samples;
    Eigen::Index entry = 0;
    if (worst_entry) r.summary.entry_relative_rms_error.maxCoeff(&entry);
    const bool relative = options.fit.weighting == Weighting::kInverseMagnitude;
    Misfit m;
    m.value.resize(k);
    for (Eigen::Index i = 0; i < k; ++i) {
      if (worst_entry) {
        const double scale = std::abs(data.samples(i, entry));
        m.value[i] = std::abs(diff(i, entry)) / (relative && scale > 0.0 ? scale : 1.0);
      } else {
        m.value[i] = diff.row(i).norm() / (relative && sample_norm[i] > 0.0 ? sample_norm[i] : 1.0);
      }
    }
    double lag = 0.0;
    const double total = diff.squaredNorm();
    for (Eigen::Index i = 0; i + 1 < k; ++i) {
      lag += (diff.row(i).conjugate().cwiseProduct(diff.row(i + 1))).sum().real();
    }
    m.correlation = total > 0.0 ? lag / total : 0.0;
    return m;
  };
  // The frequencies (rad/s) of the significant local maxima of the misfit, largest first.
  const auto peaks = [&](const Misfit& m) {
    std::vector<std::pair<double, Eigen::Index>> found;
    const double largest = m.value.maxCoeff();
    for (Eigen::Index i = 0; i < k; ++i) {
      const bool left = i == 0 || m.value[i] > m.value[i - 1];
      const bool right = i + 1 == k || m.value[i] >= m.value[i + 1];
      if (left && right && m.value[i] >= kPeakFraction * largest) found.emplace_back(m.value[i], i);
    }
    std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x > y; });
    std::vector<double> beta;
    for (const auto& p : found) {
      double b = omega[p.second];
      if (!(b > 0.0)) b = k > 1 ? omega[1] : 1.0;
      beta.push_back(b);
    }
    return beta;
  };

  // Growth. With growth_iterations the fits on the way are capped (their poles only seed
  // the next order); the chosen one is then run to convergence.
  const int cap = options.growth_iterations;
  // Trials below an order that meets the target start from its poles: a smaller order that
  // can meet it does so within a few iterations.
  const int trial_cap = cap > 0 ? std::min(cap, kTrialIterations) : 0;
  VectorFitResult current =
      run(options.initial_order, options.fit.initial_poles,
          options.fit.initial_poles.size() > 0 ? "given initial poles" : "initial poles", cap);
  int order = options.initial_order;
  const auto finish = [&](VectorFitResult& fit) {
    const int fit_order = static_cast<int>(fit.model.order());
    if (cap > 0 && fit.summary.status == VectorFitStatus::kMaxIterations &&
        fit.summary.iterations >= cap) {
      const VectorFitResult continued =
          run(fit_order, fit.model.poles, "continued to convergence", 0);
      // Relocation does not lower the error monotonically: a capped fit that meets the target
      // is kept when continuing it loses the target.
      if (meets(continued) || !meets(fit)) fit = continued;
    }
  };
  VectorFitResult best = current;
  std::optional<VectorFitResult> failed_below;  // the largest order known to miss the target
  bool at_floor = false;
  while (!meets(current) && order + 2 <= max_order) {
    const Misfit m = misfit(current);
    const bool white = m.correlation < kWhiteMisfitCorrelation;
    std::vector<double> beta = peaks(m);
    // Far from the target: a pair at each significant error peak (at most kMaxGrowthFactor
    // times the pairs there are); near a noise floor (white misfit): one pair, to confirm.
    const int pairs_now = std::max(1, order / 2);
    // Without pruning the search cannot come back down from an overshoot: one pair per step.
    int add = white || !options.prune
                  ? 1
                  : std::min(static_cast<int>(beta.size()), kMaxGrowthFactor * pairs_now);
    add = std::max(1, std::min(add, (max_order - order) / 2));
    std::vector<Complex> u = units(current.model.poles);
    {
      // A peak at the frequency of a pole the fit has already is that pole still moving
      // (a capped fit); one more there is rarely needed, so those peaks come last.
      std::vector<double> away;
      std::vector<double> near;
      for (const double b : beta) {
        bool close = false;
        for (const Complex& a : u) close = close || std::abs(a.imag() - b) < kNearPoleFraction * b;
        (close ? near : away).push_back(b);
      }
      if (!away.empty() && static_cast<int>(away.size()) < add) add = static_cast<int>(away.size());
      beta = away;
      beta.insert(beta.end(), near.begin(), near.end());
    }
    if (beta.empty()) beta.push_back(omega[k - 1]);
    std::string where;
    for (int p = 0; p < add; ++p) {
      const double b = beta[static_cast<std::size_t>(p) % beta.size()];
      u.emplace_back(-options.fit.initial_damping * b, b);
      where += fmt::format("{}{:.6g}", p == 0 ? "" : ", ", hzFromRadPerSecond(b));
    }
    failed_below = current;
    order += 2 * add;
    current = run(
        order, arrange(u),
        add == 1
            ? fmt::format("added a pair at {} Hz (largest error)", where)
            : fmt::format("added a pair at each of the {} largest error peaks ({} Hz)", add, where),
        cap);
    const bool improved = measured(current) < (1.0 - kMinImprovement) * measured(best);
    if (measured(current) < measured(best)) best = current;
    if (meets(current)) break;
    // Noise floor: a white misfit that one more pair does not lower.
    if (white && !improved) {
      at_floor = true;
      break;
    }
    // A white misfit after growing: when the order two below does as well (its residues
    // alone), the error had already stopped improving there; no need to grow past it.
    const VectorXcd start_below = prunedTo(current.model, order - 2);
    const int below = static_cast<int>(start_below.size());
    const int known_to_miss = static_cast<int>(failed_below->model.order());
    if (below > known_to_miss && misfit(current).correlation < kWhiteMisfitCorrelation) {
      const VectorFitResult down =
          run(below, start_below,
              fmt::format("noise check: order {} without the least significant poles "
                          "(residues only)",
                          below),
              0, true);
      if (measured(down) <= kFloorMargin * measured(current)) {
        at_floor = true;
        break;
      }
    }
  }

  // Bisection between the largest order known to miss the target and the smallest known to
  // meet it (or, at a noise floor, to be at the floor): the trial starts from the larger
  // fit's poles without its least significant ones.
  const double floor_error = measured(best);
  const auto good = [&](const VectorFitResult& r) {
    return at_floor ? measured(r) <= kFloorMargin * floor_error : meets(r);
  };
  // A trial of a smaller order from a larger fit's poles: first the residues of those poles
  // alone (one least-squares solve); relocated (trial_cap iterations) only when that misses
  // the goal by less than kHopelessFactor.
  const auto trialFit = [&](int trial_order, const VectorXcd& start, const std::string& action,
                            double goal) {
    VectorFitResult r = run(trial_order, start, action + " (residues only)", 0, true);
    if (good(r) || measured(r) > kHopelessFactor * goal) return r;
    return run(trial_order, start, action, trial_cap);
  };
  std::string failed_smaller;
  int lo = failed_below ? static_cast<int>(failed_below->model.order()) : 0;
  if (at_floor) current = best;
  // Without a smaller order known to miss (the initial order met the target) only pruning
  // looks below.
  if ((failed_below || at_floor) && good(current) && (options.prune || at_floor)) {
    if (!at_floor) {
      // First the significance gap: drop every unit whose term peaks below the target (of
      // the RMS response) at once. When that still meets the target, the units left are all
      // significant and pruning (one unit at a time) takes it from there.
      const std::vector<std::pair<Complex, double>> ranked = bySignificance(current.model);
      int negligible_order = static_cast<int>(current.model.order());
      for (const auto& unit : ranked)
        if (unit.second < target * rms_norm) negligible_order -= unit.first.imag() > 0.0 ? 2 : 1;
      const int hi = static_cast<int>(current.model.order());
      if (negligible_order > lo && negligible_order < hi) {
        VectorFitResult trial =
            trialFit(negligible_order, prunedTo(current.model, negligible_order),
                     fmt::format("removed the {} poles whose terms peak below the target",
                                 hi - negligible_order),
                     target);
        if (good(trial)) {
          current = std::move(trial);
          lo = static_cast<int>(current.model.order()) - 2;
        } else {
          failed_smaller = fmt::format("order {} (negligible poles removed) gave {:.3e}",
                                       negligible_order, measured(trial));
          lo = negligible_order;
        }
      }
    }
    if (at_floor) {
      // Largest tried order below the best one whose error is above the floor band.
      lo = 0;
      for (const Tried& t : tried)
        if (t.order < current.model.order() && !(t.error <= kFloorMargin * floor_error))
          lo = std::max(lo, t.order);
    }
    while (static_cast<int>(current.model.order()) - lo > 2) {
      const int hi = static_cast<int>(current.model.order());
      const int mid = lo + (hi - lo) / 2;
      const VectorXcd start = prunedTo(current.model, mid);
      const int trial_order = static_cast<int>(start.size());
      if (trial_order <= lo || trial_order >= hi) break;
      VectorFitResult trial = trialFit(
          trial_order, start,
          fmt::format("bisection: order {} from the {} poles without the least significant",
                      trial_order, hi),
          at_floor ? kFloorMargin * floor_error : target);
      if (good(trial)) {
        current = std::move(trial);
      } else {
        failed_smaller =
            fmt::format("order {} (bisection) gave {:.3e}", trial_order, measured(trial));
        lo = trial_order;
      }
    }
  }

  if (at_floor) {
    finish(current);
    out.fit = current;
    out.order = static_cast<int>(out.fit.model.order());
    out.target_reached = meets(out.fit);
    out.noise_floor = true;
    out.noise_floor_order = out.order;
    out.noise_floor_error = measured(out.fit);
    int highest = 0;
    for (const Tried& t : tried) highest = std::max(highest, t.order);
    if (out.fit.summary.usable() && !out.target_reached) {
      out.fit.summary.status = VectorFitStatus::kToleranceNotReached;
    }
    out.reason = fmt::format(
        "noise floor: the {} stopped improving at order {} ({:.3e}; up to order {} it stayed "
        "within {:.0f} % of the best, {:.3e}, and the misfit is white like noise), so the target "
        "{:.1e} is out of reach",
        measure_name, out.order, out.noise_floor_error, highest, 100.0 * (kFloorMargin - 1.0),
        floor_error, target);
    if (out.fit.summary.status == VectorFitStatus::kToleranceNotReached)
      out.fit.summary.message += "; " + out.reason;
    return out;
  }

  if (!meets(current)) {
    finish(current);
    if (measured(current) < measured(best)) best = current;
    out.fit = measured(best) < measured(current) ? best : current;
    out.order = static_cast<int>(out.fit.model.order());
    out.target_reached = false;
    if (out.fit.summary.status == VectorFitStatus::kConverged) {
      out.fit.summary.status = VectorFitStatus::kToleranceNotReached;
      out.fit.summary.message +=
          fmt::format("; the {} {:.3e} is above the target {:.1e}",
                      worst_entry ? "worst entry's relative RMS error" : "relative RMS error",
                      measured(out.fit), target);
    }
    out.reason = fmt::format(
        "target {:.1e} not reached up to order {} (max_order {}{}); the best fit, order {}, has "
        "a {} of {:.3e}",
        target, order, options.max_order,
        max_order < options.max_order ? fmt::format(", {} allowed by the samples", max_order) : "",
        out.order, measure_name, measured(out.fit));
    return out;
  }

  // Pruning, one unit at a time, while the smaller model meets the target (down to the order
  // the bisection already found to miss it).
  if (options.prune) {
    while (current.model.order() > 1) {
      const std::vector<std::pair<Complex, double>> ranked = bySignificance(current.model);
      if (ranked.size() < 2) break;
      const Complex least = ranked.front().first;
      std::vector<Complex> smaller;
      for (std::size_t i = 1; i < ranked.size(); ++i) smaller.push_back(ranked[i].first);
      const VectorXcd poles = arrange(smaller);
      const int smaller_order = static_cast<int>(poles.size());
      if (smaller_order <= lo && !failed_smaller.empty()) break;
      const VectorFitResult trial =
          trialFit(smaller_order, poles,
                   fmt::format("removed {} (least significant, peak {:.2e} of the RMS response)",
                               describe(least), ranked.front().second / rms_norm),
                   target);
      if (!meets(trial)) {
        failed_smaller = fmt::format("order {} (without {}) gave {:.3e}", smaller_order,
                                     describe(least), measured(trial));
        break;
      }
      current = trial;
    }
  }
  finish(current);
  out.fit = current;
  out.order = static_cast<int>(current.model.order());
  out.target_reached = true;
  out.reason = fmt::format(
      "order {} meets the target {:.1e} ({} {:.3e}){}", out.order, target, measure_name,
      measured(current),
      failed_smaller.empty()
          ? (out.order == options.initial_order ? std::string("; it is the initial order")
                                                : std::string())
          : "; the next smaller model, " + failed_smaller + ", does not");
  return out;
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
