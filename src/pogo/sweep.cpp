// lvstab pogo — the sweep along the flight with tracked modes (see sweep.h).
#include "lvstab/pogo/sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "analysis_internal.h"
#include "lvstab/core/error.h"
#include "lvstab/pogo/margins.h"
#include "margins_internal.h"
#include "newton.h"

namespace lvstab::pogo {

namespace {

/// T1 counts as on the grid when within this share of DT of a grid time.
constexpr double kGridShare = 1e-9;

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int severity(PogoStatus status) {
  switch (status) {
    case PogoStatus::kOk:
      return 0;
    case PogoStatus::kNotConverged:
      return 1;
    case PogoStatus::kIncomplete:
      return 2;
    case PogoStatus::kFailed:
      return 3;
  }
  return 3;
}

bool tracked(const Root& r) {
  return r.s.imag() > 0.0 && (r.kind == RootKind::kBand || r.kind == RootKind::kOutsideBand);
}

/// A mode seen at the previous time: where it was, where before, its null vector.
struct Active {
  std::size_t mode = 0;  ///< index into SweepResult::modes
  Complex s_last, s_prev;
  double t_last = 0.0, t_prev = 0.0;
  bool has_prev = false;
  VectorXcd x;
  [[nodiscard]] Complex predict(double t) const {
    if (!has_prev || t_last <= t_prev) return s_last;
    return s_last + (s_last - s_prev) * ((t - t_last) / (t_last - t_prev));
  }
};

/// A root of the current time to be matched.
struct Candidate {
  std::size_t root = 0;  ///< index into the step's roots
  VectorXcd x;
};

double mac(const VectorXcd& a, const VectorXcd& b, const MatrixXcd& mass) {
  const Complex ab = a.dot(mass * b);
  const double aa = std::abs(a.dot(mass * a));
  const double bb = std::abs(b.dot(mass * b));
  return aa > 0.0 && bb > 0.0 ? std::norm(ab) / (aa * bb) : 0.0;
}

struct Pair {
  std::size_t active = 0, candidate = 0;
  double cost = 0.0, mac = 0.0;
};

/// Greedy matching in increasing cost (distance to the prediction + 1 - MAC).
std::vector<Pair> matchModes(const std::vector<Active>& active,
                             const std::vector<Candidate>& candidates,
                             const std::vector<Root>& roots, const MatrixXcd& mass, double time_s,
                             const SweepOptions& options) {
  std::vector<Pair> pairs;
  for (std::size_t a = 0; a < active.size(); ++a) {
    const Complex predicted = active[a].predict(time_s);
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      const double jump = std::abs(roots[candidates[c].root].s - predicted) / std::abs(predicted);
      if (!(jump <= options.max_relative_jump)) continue;
      const double m = mac(active[a].x, candidates[c].x, mass);
      if (m < options.min_mac) continue;
      pairs.push_back({a, c, jump + (1.0 - m), m});
    }
  }
  std::sort(pairs.begin(), pairs.end(),
            [](const Pair& p, const Pair& q) { return p.cost < q.cost; });
  std::vector<bool> a_used(active.size(), false), c_used(candidates.size(), false);
  std::vector<Pair> accepted;
  for (const Pair& p : pairs) {
    if (a_used[p.active] || c_used[p.candidate]) continue;
    a_used[p.active] = c_used[p.candidate] = true;
    accepted.push_back(p);
  }
  return accepted;
}

/// The poles of a fit whose residue was kept (rank > 0): those of R itself. The surplus
/// poles (negligible residues) wander from fit to fit and would only mislead the next one.
VectorXcd significantPoles(const ImpedanceFit& fit) {
  std::vector<Complex> kept;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k)
    if (fit.ranks[static_cast<std::size_t>(k)] > 0) kept.push_back(fit.poles(k));
  VectorXcd out(static_cast<Eigen::Index>(kept.size()));
  for (std::size_t i = 0; i < kept.size(); ++i) out(static_cast<Eigen::Index>(i)) = kept[i];
  return out;
}

std::vector<Complex> feedPoles(const PogoResult& r) {
  std::vector<Complex> poles;
  if (!r.fast) return poles;
  const ImpedanceFit& fit = r.fast->fit;
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k)
    if (fit.ranks[static_cast<std::size_t>(k)] > 0) poles.push_back(fit.poles(k));
  return poles;
}

/// The tracker's state between times.
class Tracker {
 public:
  Tracker(const SweepOptions& options, SweepResult& out) : options_(options), out_(out) {}

  /// Matches the roots of step k with the modes of step k-1, starts and names new modes, and
  /// gives every tracked root its mode's name.
  void add(std::size_t k, const CoupledProblem& problem, double omega_ref) {
    SweepStep& step = out_.steps[k];
    std::vector<Root>& roots = step.result.roots;
    step.mode_of_root.assign(roots.size(), 0);
    std::vector<Candidate> candidates;
    for (std::size_t i = 0; i < roots.size(); ++i) {
      if (!tracked(roots[i])) continue;
      const bool shaped = roots[i].mode_shape.size() == problem.size();
      candidates.push_back(
          {i, shaped ? roots[i].mode_shape : detail::residualAt(problem, roots[i].s, omega_ref).x});
    }
    const MatrixXcd mass = problem.mass().cast<Complex>();
    const std::vector<Pair> pairs =
        matchModes(active_, candidates, roots, mass, step.time_s, options_);
    std::vector<Active> next;
    std::vector<bool> matched(candidates.size(), false);
    for (const Pair& p : pairs) {
      matched[p.candidate] = true;
      Active a = active_[p.active];
      a.s_prev = a.s_last;
      a.t_prev = a.t_last;
      a.has_prev = true;
      next.push_back(attach(a, k, candidates[p.candidate], p.mac));
    }
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (matched[c]) continue;
      TrackedMode mode;
      mode.id = static_cast<int>(out_.modes.size()) + 1;
      out_.modes.push_back(mode);
      Active a;
      a.mode = out_.modes.size() - 1;
      next.push_back(attach(a, k, candidates[c], 1.0));
    }
    active_ = std::move(next);
    nameNewModes(k, problem, omega_ref);
    for (const Active& a : active_) {
      const TrackedMode& mode = out_.modes[a.mode];
      Root& root = roots[mode.points.back().root_index];
      root.origin = mode.name;
      root.feed_origin = mode.feed_origin;
      root.origin_s = mode.origin_s;
      refreshPoint(a.mode);
    }
    followUncoupled(problem, step.result);
  }

  /// The roots of step k predicted at time t: a tracked root by its mode's linear
  /// extrapolation from its last two times (Active::predict), any other as it is.
  [[nodiscard]] std::vector<Complex> predictedRoots(std::size_t k, double t) const {
    const SweepStep& step = out_.steps[k];
    std::vector<Complex> out;
    out.reserve(step.result.roots.size());
    for (std::size_t i = 0; i < step.result.roots.size(); ++i) {
      Complex s = step.result.roots[i].s;
      const int id = i < step.mode_of_root.size() ? step.mode_of_root[i] : 0;
      for (const Active& a : active_)
        if (id > 0 && out_.modes[a.mode].id == id) s = a.predict(t);
      out.push_back(s);
    }
    return out;
  }

 private:
  Active attach(Active a, std::size_t k, const Candidate& c, double m) {
    const SweepStep& step = out_.steps[k];
    const Root& root = step.result.roots[c.root];
    TrackPoint p;
    p.step = static_cast<int>(k);
    p.time_s = step.time_s;
    p.root = root;
    p.root_index = c.root;
    p.margins = c.root < step.result.margins.size() ? step.result.margins[c.root] : std::nullopt;
    p.mac_with_previous = m;
    out_.modes[a.mode].points.push_back(p);
    out_.steps[k].mode_of_root[c.root] = out_.modes[a.mode].id;
    a.s_last = root.s;
    a.t_last = step.time_s;
    a.x = c.x;
    return a;
  }

  /// Band roots of modes without a name: named by continuation to zero coupling at this time
  /// (the first analysis names its band roots itself).
  void nameNewModes(std::size_t k, const CoupledProblem& problem, double omega_ref) {
    SweepStep& step = out_.steps[k];
    std::vector<Root> unnamed;
    std::vector<std::size_t> owner;
    for (const Active& a : active_) {
      TrackedMode& mode = out_.modes[a.mode];
      if (mode.named()) continue;
      const Root& root = step.result.roots[mode.points.back().root_index];
      if (root.kind != RootKind::kBand) continue;
      // One continuation per mode: a mode it could not name stays unnamed (retrying at every
      // time cost a sweep more than all its analyses).
      if (a.mode < naming_tried_.size() && naming_tried_[a.mode]) continue;
      if (naming_tried_.size() <= a.mode) naming_tried_.resize(a.mode + 1, false);
      naming_tried_[a.mode] = true;
      if (!root.origin.empty()) {
        adopt(mode, root);
        continue;
      }
      unnamed.push_back(root);
      owner.push_back(a.mode);
    }
    if (unnamed.empty()) return;
    const FastResult* fast = step.result.fast ? &*step.result.fast : nullptr;
    nameByContinuation(namingProblem(problem, fast), feedPoles(step.result), omega_ref, unnamed);
    for (std::size_t i = 0; i < unnamed.size(); ++i)
      if (!unnamed[i].origin.empty()) adopt(out_.modes[owner[i]], unnamed[i]);
  }

  /// Each named mode's uncoupled root at this time: the uncoupled mode of its kind nearest to
  /// its previous uncoupled root (at its naming: its origin, an uncoupled mode of this time).
  void followUncoupled(const CoupledProblem& problem, const PogoResult& result) {
    const std::vector<Complex> structure = detail::structuralModes(problem);
    std::vector<Complex> feed;
    for (const Complex& p : feedPoles(result))
      if (p.imag() > 0.0) feed.push_back(p);
    for (const Active& a : active_) {
      TrackedMode& mode = out_.modes[a.mode];
      if (!mode.named()) continue;
      const std::vector<Complex>& set = mode.feed_origin ? feed : structure;
      if (set.empty()) continue;
      const std::size_t n = mode.points.size();
      const TrackPoint* prev = n > 1 ? &mode.points[n - 2] : nullptr;
      const Complex from = prev && prev->uncoupled_s ? *prev->uncoupled_s : mode.origin_s;
      const auto nearest = std::min_element(set.begin(), set.end(), [from](Complex x, Complex y) {
        return std::abs(x - from) < std::abs(y - from);
      });
      mode.points.back().uncoupled_s = *nearest;
    }
  }

  static void adopt(TrackedMode& mode, const Root& root) {
    mode.name = root.origin;
    mode.feed_origin = root.feed_origin;
    mode.origin_s = root.origin_s;
  }

  /// The point's copy of the root after the name was given to the step's root.
  void refreshPoint(std::size_t mode_index) {
    TrackPoint& p = out_.modes[mode_index].points.back();
    const Root& r = out_.steps[static_cast<std::size_t>(p.step)].result.roots[p.root_index];
    p.root = r;
  }

  const SweepOptions& options_;
  SweepResult& out_;
  std::vector<Active> active_;
  std::vector<bool> naming_tried_;  ///< per mode index: continuation to zero coupling tried
};

}  // namespace

std::vector<double> sweepTimes(double t0_s, double dt_s, double t1_s) {
  if (!std::isfinite(t0_s) || !std::isfinite(dt_s) || !std::isfinite(t1_s) || !(dt_s > 0.0) ||
      t1_s < t0_s) {
    throw InputError(fmt::format(
        "sweep T0:DT:T1: expected finite times with DT > 0 and T1 >= T0, found {}:{}:{}", t0_s,
        dt_s, t1_s));
  }
  const double span = (t1_s - t0_s) / dt_s;
  if (span + 1.0 > kMaxSweepTimes) {
    throw InputError(
        fmt::format("sweep T0:DT:T1: expected at most {} times, found {}:{}:{} ({:.0f})",
                    kMaxSweepTimes, t0_s, dt_s, t1_s, std::floor(span) + 1.0));
  }
  const auto count = static_cast<int>(std::floor(span + kGridShare)) + 1;
  std::vector<double> times;
  times.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) times.push_back(std::min(t0_s + i * dt_s, t1_s));
  return times;
}

void SweepOptions::validate() const {
  if (times_s.empty() || times_s.size() > static_cast<std::size_t>(kMaxSweepTimes)) {
    throw InputError(fmt::format("sweep times: expected 1 to {} times, found {}", kMaxSweepTimes,
                                 times_s.size()));
  }
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    if (!std::isfinite(times_s[i]) || (i > 0 && !(times_s[i] > times_s[i - 1]))) {
      throw InputError(fmt::format(
          "sweep times: expected finite, strictly increasing times, found {} after {}", times_s[i],
          i > 0 ? times_s[i - 1] : std::numeric_limits<double>::quiet_NaN()));
    }
  }
  if (!(min_mac >= 0.0 && min_mac <= 1.0))
    throw InputError(fmt::format("sweep min_mac: expected a value in [0, 1], found {}", min_mac));
  if (!(max_relative_jump > 0.0 && max_relative_jump <= 10.0)) {
    throw InputError(fmt::format("sweep max_relative_jump: expected a value in (0, 10], found {}",
                                 max_relative_jump));
  }
  if (!(coalescence_share > 0.0 && coalescence_share < 1.0)) {
    throw InputError(fmt::format("sweep coalescence_share: expected a value in (0, 1), found {}",
                                 coalescence_share));
  }
}

namespace {

void summarizeMode(TrackedMode& mode) {
  mode.min_damping_ratio = std::numeric_limits<double>::infinity();
  for (const TrackPoint& p : mode.points) {
    if (p.root.dampingRatio() < mode.min_damping_ratio) {
      mode.min_damping_ratio = p.root.dampingRatio();
      mode.min_damping_time_s = p.time_s;
    }
    if (p.root.growing() && !mode.first_growth_time_s) mode.first_growth_time_s = p.time_s;
    mode.min_mac = std::min(mode.min_mac, p.mac_with_previous);
  }
}

/// The point of a mode at step k (nullptr when it has none there).
const TrackPoint* pointAt(const TrackedMode& mode, int k) {
  for (const TrackPoint& p : mode.points)
    if (p.step == k) return &p;
  return nullptr;
}

/// The uncoupled frequency of a mode at step k (nullopt when it has none there).
std::optional<double> uncoupledHzAt(const TrackedMode& mode, int k) {
  const TrackPoint* p = pointAt(mode, k);
  if (!p || !p->uncoupled_s) return std::nullopt;
  return p->uncoupled_s->imag() / (2.0 * std::numbers::pi);
}

/// |f_feed - f_structure| / f_structure of the coupled roots at step k.
double coupledShareAt(const TrackedMode& feed, const TrackedMode& st, int k) {
  const TrackPoint* a = pointAt(feed, k);
  const TrackPoint* b = pointAt(st, k);
  if (!a || !b) return std::numeric_limits<double>::quiet_NaN();
  return std::abs(a->root.frequencyHz() - b->root.frequencyHz()) / b->root.frequencyHz();
}

std::vector<Coalescence> findCoalescences(const SweepResult& r, double share) {
  std::vector<Coalescence> events;
  for (const TrackedMode& feed : r.modes) {
    if (!feed.named() || !feed.feed_origin) continue;
    for (const TrackedMode& st : r.modes) {
      if (!st.named() || st.feed_origin) continue;
      std::optional<Coalescence> open;
      for (int k = 0; k <= static_cast<int>(r.steps.size()); ++k) {
        std::optional<double> ff, fs;
        if (k < static_cast<int>(r.steps.size())) {
          ff = uncoupledHzAt(feed, k);
          fs = uncoupledHzAt(st, k);
        }
        const bool close = ff && fs && std::abs(*ff - *fs) <= share * *fs;
        const double t = k < static_cast<int>(r.steps.size())
                             ? r.steps[static_cast<std::size_t>(k)].time_s
                             : 0.0;
        if (close) {
          const double d = std::abs(*ff - *fs) / *fs;
          if (!open) {
            open = Coalescence{feed.id, st.id, t, t, t, d, *fs, coupledShareAt(feed, st, k)};
          }
          open->end_time_s = t;
          if (d < open->closest_share) {
            open->closest_share = d;
            open->closest_time_s = t;
            open->frequency_hz = *fs;
            open->coupled_share = coupledShareAt(feed, st, k);
          }
        } else if (open) {
          events.push_back(*open);
          open.reset();
        }
      }
    }
  }
  std::sort(events.begin(), events.end(), [](const Coalescence& a, const Coalescence& b) {
    return a.start_time_s < b.start_time_s;
  });
  return events;
}

/// The count of the result matched the roots found (no search needed).
bool completeCount(const PogoResult& r) {
  return r.exact && r.exact->completeness.status == CompletenessStatus::kComplete;
}

/// The fast method's stand-in for the next time of a sweep with an unchanging R: this time's
/// fit, and its roots predicted at the next time (Tracker::predictedRoots) as the starts of the
/// exact method.
std::shared_ptr<const FastResult> continuation(const FastResult& fast,
                                               std::vector<Complex> starts) {
  auto next = std::make_shared<FastResult>(fast);
  next->eigenvalues = std::move(starts);
  return next;
}

}  // namespace

/// A sweep whose fits relocate (R moves with time) tries the previous poles' residues alone
/// again every this many times (R may stop moving, e.g. after a table's last time).
constexpr std::size_t kResiduesRetryEvery = 16;

SweepResult sweep(const ProblemAtTime& problem_at, const PogoOptions& options,
                  const SweepOptions& sweep_options) {
  options.validate();
  sweep_options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  SweepResult out;
  out.steps.resize(sweep_options.times_s.size());
  Tracker tracker(sweep_options, out);
  PogoOptions step_options = options;
  step_options.margins = sweep_options.margins;
  const double omega_ref = options.band.omegaMax();
  for (std::size_t k = 0; k < sweep_options.times_s.size(); ++k) {
    const auto tk = std::chrono::steady_clock::now();
    SweepStep& step = out.steps[k];
    step.time_s = sweep_options.times_s[k];
    const CoupledProblem problem = problem_at(step.time_s);
    step_options.name_roots = k == 0;
    step.result = analyze(problem, step_options);
    if (step_options.fast.continued) {
      ++out.continued_steps;
      if (!completeCount(step.result)) {  // a root entered or left the region: afresh
        ++out.continuation_fallbacks;
        step_options.fast.continued.reset();
        step_options.refine.known_poles_of_r.reset();
        step.result = analyze(problem, step_options);
      }
    }
    if (step.result.fast) step.fit_iterations = step.result.fast->fit_total_iterations;
    out.total_fit_iterations += step.fit_iterations;
    tracker.add(k, problem, omega_ref);
    if (!step.result.stable && !out.first_growth_time_s) out.first_growth_time_s = step.time_s;
    if (severity(step.result.status) > severity(out.status)) {
      out.status = step.result.status;
      out.status_time_s = step.time_s;
    }
    if (sweep_options.warm_start && step.result.fast && step.result.status != PogoStatus::kFailed) {
      step_options.fast.initial_poles = significantPoles(step.result.fast->fit);
      // The previous poles' residues alone are tried first on the next time after the first
      // time and while that keeps working (an R that does not move); after a time whose fit
      // relocated (R moved) the next relocates at once instead of paying a residue pass that
      // misses, and the residues are tried again every kResiduesRetryEvery times.
      step_options.fast.initial_poles_residues_first =
          k == 0 || step.fit_iterations == 0 || (k + 1) % kResiduesRetryEvery == 0;
      step_options.extra_starts.clear();
      for (const Root& r : step.result.roots)
        if (tracked(r)) step_options.extra_starts.push_back(r.s);
    }
    step_options.fast.continued.reset();
    step_options.refine.known_poles_of_r.reset();
    if (sweep_options.constant_impedance && step.result.fast && completeCount(step.result) &&
        k + 1 < sweep_options.times_s.size()) {
      step_options.fast.continued =
          continuation(*step.result.fast, tracker.predictedRoots(k, sweep_options.times_s[k + 1]));
      step_options.refine.known_poles_of_r =
          std::make_shared<const std::vector<PoleOfR>>(step.result.exact->completeness.poles_of_r);
    }
    step.seconds = secondsSince(tk);
    if (sweep_options.progress)
      sweep_options.progress(static_cast<int>(k) + 1, static_cast<int>(out.steps.size()),
                             step.time_s);
  }
  for (TrackedMode& mode : out.modes) summarizeMode(mode);
  out.coalescences = findCoalescences(out, sweep_options.coalescence_share);
  out.seconds = secondsSince(t0);
  return out;
}

double SweepResult::meanFitIterations() const {
  return steps.empty() ? 0.0 : static_cast<double>(total_fit_iterations) / steps.size();
}

const TrackedMode* SweepResult::mode(int id) const {
  for (const TrackedMode& m : modes)
    if (m.id == id) return &m;
  return nullptr;
}

std::string SweepResult::briefReport() const {
  return fmt::format(
      "pogo sweep: {} times ({} continued, {} of them afresh), {} tracked modes, {} "
      "coalescence(s), {}, status {}, {:.1f} fit iterations per time, {:.1f} ms",
      steps.size(), continued_steps, continuation_fallbacks, modes.size(), coalescences.size(),
      first_growth_time_s ? fmt::format("first growing root at {} s", *first_growth_time_s)
                          : std::string("no root grows"),
      toString(status), meanFitIterations(), 1e3 * seconds);
}

}  // namespace lvstab::pogo
