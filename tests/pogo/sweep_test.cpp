// The POGO sweep: every time equals a one-time analysis; tracked modes keep their names when a
// feed mode crosses a structural mode (eigenvector continuity checked with null vectors from
// an SVD of T, independent of the tracker's); the coalescence time against the crossing of the
// uncoupled frequencies.
#include "lvstab/pogo/sweep.h"

#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "lvstab/core/error.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/vehicle.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kSameRoot = 1e-10;  ///< |s_sweep - s_alone| / |s| (the issue's figure)

/// A two-DOF structure (DOF 0: 12 Hz, DOF 1: 25 Hz, joined by a weak spring) and a feed line
/// with one mode whose frequency rises linearly, f_p(t) = 15 + t Hz, coupled to DOF 0 only:
///   R(s)(3,0) = b s / (s^2 + 2 zp wp s + wp^2)   (thrust on DOF 0 from its velocity).
/// The feed mode crosses the 25 Hz structural mode at t = 10 s.
struct CrossingCase {
  double m = 100.0;
  double f0_hz = 12.0, f1_hz = 25.0;
  double spring_share = 0.02;  ///< joining spring / k0
  double zeta = 0.01, zp = 0.05, b_share = 0.02;
  [[nodiscard]] double feedHz(double t) const { return 15.0 + t; }
  [[nodiscard]] CoupledProblem at(double t) const {
    const double k0 = m * std::pow(2 * kPi * f0_hz, 2);
    const double k1 = m * std::pow(2 * kPi * f1_hz, 2);
    const double kc = spring_share * k0;
    MatrixXd mm = m * MatrixXd::Identity(2, 2);
    MatrixXd kk(2, 2);
    kk << k0 + kc, -kc, -kc, k1 + kc;
    MatrixXd cc(2, 2);
    cc << 2 * zeta * std::sqrt(k0 * m), 0.0, 0.0, 2 * zeta * std::sqrt(k1 * m);
    const double wp = 2 * kPi * feedHz(t);
    const double b = b_share * m * wp * wp;
    const double z = zp;
    return CoupledProblem(mm, cc, kk, CouplingDofs{0, 0, 0}, [b, z, wp](Complex s) {
      MatrixXcd r = MatrixXcd::Zero(4, 2);
      r(3, 0) = b * s / (s * s + 2.0 * z * wp * s + wp * wp);
      return r;
    });
  }
};

/// The null vector of T(s) (physical DOFs) from a full SVD: independent of the tracker.
VectorXcd nullVector(const CoupledProblem& p, Complex s) {
  MatrixXcd t(p.size(), p.size());
  const MatrixXcd r = p.impedance(s);
  t = (s * s) * p.mass().cast<Complex>() + s * p.damping().cast<Complex>() +
      p.stiffness().cast<Complex>();
  const CouplingDofs& d = p.dofs();
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < 2; ++j)
      t(d.forceDofs()[i], d.velocityDofs()[j]) -=
          s * r(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
  const Eigen::JacobiSVD<MatrixXcd> svd(t, Eigen::ComputeFullV);
  return svd.matrixV().col(p.size() - 1);
}

double massMac(const VectorXcd& a, const VectorXcd& b, const MatrixXd& mass) {
  const MatrixXcd mc = mass.cast<Complex>();
  return std::norm(a.dot(mc * b)) / (std::abs(a.dot(mc * a)) * std::abs(b.dot(mc * b)));
}

/// Every band root of `a` has a root of `b` within kSameRoot, and the counts agree.
void expectSameBandRoots(const PogoResult& a, const PogoResult& b, double t) {
  ASSERT_EQ(a.bandRootCount(), b.bandRootCount()) << "t = " << t;
  for (const Root& ra : a.roots) {
    if (ra.kind != RootKind::kBand) continue;
    double best = 1e300;
    for (const Root& rb : b.roots) best = std::min(best, std::abs(ra.s - rb.s) / std::abs(ra.s));
    EXPECT_LE(best, kSameRoot) << "t = " << t << " root " << ra.s;
  }
}

TEST(Sweep, TimesOfTheGrid) {
  const std::vector<double> t = sweepTimes(0.0, 1.0, 150.0);
  ASSERT_EQ(t.size(), 151u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), 150.0);
  EXPECT_EQ(sweepTimes(0.0, 0.3, 1.0).size(), 4u);  // 0, 0.3, 0.6, 0.9
  EXPECT_EQ(sweepTimes(5.0, 1.0, 5.0).size(), 1u);
  EXPECT_THROW(sweepTimes(0.0, 0.0, 1.0), InputError);
  EXPECT_THROW(sweepTimes(2.0, 1.0, 1.0), InputError);
  EXPECT_THROW(sweepTimes(0.0, 1e-9, 1.0), InputError);
  SweepOptions o;
  o.times_s = {0.0, 1.0, 1.0};
  EXPECT_THROW(o.validate(), InputError);
}

TEST(Sweep, CrossingKeepsBothNamesWithContinuousEigenvectorsAndReportsTheCoalescence) {
  const CrossingCase c;
  SweepOptions so;
  so.times_s = sweepTimes(0.0, 0.5, 20.0);
  const SweepResult r = sweep([&c](double t) { return c.at(t); }, PogoOptions{}, so);
  EXPECT_EQ(r.status, PogoStatus::kOk) << r.briefReport();
  // The feed mode and the 25 Hz structural mode, by their names at t = 0.
  const TrackedMode* feed = nullptr;
  const TrackedMode* upper = nullptr;
  for (const TrackedMode& m : r.modes) {
    if (m.feed_origin && m.named()) feed = &m;
    if (!m.feed_origin && std::abs(m.origin_s.imag() / (2 * kPi) - c.f1_hz) < 0.5) upper = &m;
  }
  ASSERT_NE(feed, nullptr);
  ASSERT_NE(upper, nullptr);
  ASSERT_EQ(feed->points.size(), so.times_s.size()) << feed->name;
  ASSERT_EQ(upper->points.size(), so.times_s.size()) << upper->name;
  // Both keep following their uncoupled frequencies through the crossing: sorting on frequency
  // would have swapped them.
  for (std::size_t k = 0; k < so.times_s.size(); ++k) {
    const double t = so.times_s[k];
    EXPECT_NEAR(feed->points[k].root.frequencyHz(), c.feedHz(t), 0.05 * c.feedHz(t)) << t;
    EXPECT_NEAR(upper->points[k].root.frequencyHz(), c.f1_hz, 0.05 * c.f1_hz) << t;
    EXPECT_EQ(r.steps[k].result.roots[feed->points[k].root_index].origin, feed->name);
  }
  EXPECT_LT(feed->points.front().root.frequencyHz(), upper->points.front().root.frequencyHz());
  EXPECT_GT(feed->points.back().root.frequencyHz(), upper->points.back().root.frequencyHz());
  // Eigenvector continuity along each track around the crossing (t = 8..12 s), with null
  // vectors of T from an SVD, and distinct shapes across the two tracks.
  constexpr double kContinuousMac = 0.9;
  for (std::size_t k = 1; k < so.times_s.size(); ++k) {
    const double t = so.times_s[k];
    if (t < 8.0 || t > 12.0) continue;
    const CoupledProblem now = c.at(t);
    const CoupledProblem before = c.at(so.times_s[k - 1]);
    for (const TrackedMode* m : {feed, upper}) {
      const VectorXcd a = nullVector(before, m->points[k - 1].root.s);
      const VectorXcd b = nullVector(now, m->points[k].root.s);
      EXPECT_GE(massMac(a, b, now.mass()), kContinuousMac) << m->name << " at " << t;
    }
    EXPECT_LT(massMac(nullVector(now, feed->points[k].root.s),
                      nullVector(now, upper->points[k].root.s), now.mass()),
              1.0 - kContinuousMac)
        << t;
  }
  // The coalescence: around the time the uncoupled frequencies cross (t = 10 s), within a
  // step, and inside the window where they are within 5 % (|15 + t - 25| <= 1.25).
  const Coalescence* event = nullptr;
  for (const Coalescence& e : r.coalescences)
    if (e.feed_mode == feed->id && e.structure_mode == upper->id) event = &e;
  ASSERT_NE(event, nullptr);
  EXPECT_NEAR(event->closest_time_s, 10.0, 0.5);
  EXPECT_NEAR(event->start_time_s, 8.75, 0.75);
  EXPECT_NEAR(event->end_time_s, 11.25, 0.75);
  EXPECT_LE(event->closest_share, 0.05);
}

TEST(Sweep, EveryTimeEqualsAOneTimeAnalysis) {
  const CrossingCase c;
  SweepOptions so;
  so.times_s = sweepTimes(0.0, 2.0, 20.0);
  const SweepResult r = sweep([&c](double t) { return c.at(t); }, PogoOptions{}, so);
  for (const SweepStep& step : r.steps) {
    const PogoResult alone = analyze(c.at(step.time_s), PogoOptions{});
    expectSameBandRoots(step.result, alone, step.time_s);
    expectSameBandRoots(alone, step.result, step.time_s);
  }
}

/// The default example with its structural stiffness rising by 40 % over 150 s (the frequencies
/// sweep through the feed modes), as a scheduled model would give.
struct StiffeningExample {
  CoupledProblem base;
  [[nodiscard]] CoupledProblem at(double t) const {
    const double factor = 1.0 + 0.4 * t / 150.0;
    return CoupledProblem(base.mass(), base.damping(), factor * base.stiffness(), base.dofs(),
                          [this](Complex s) { return base.impedance(s); });
  }
};

TEST(Sweep, DefaultExampleEveryTimeEqualsAOneTimeAnalysisWithOneOrTwoFitIterations) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const StiffeningExample ex{coupledProblem(*v.structure, *v.propulsion)};
  SweepOptions so;
  so.times_s = sweepTimes(0.0, 15.0, 150.0);
  so.margins = MarginScope::kNone;
  const SweepResult r = sweep([&ex](double t) { return ex.at(t); }, v.pogo.options, so);
  EXPECT_EQ(r.status, PogoStatus::kOk) << r.briefReport();
  int cold_iterations = 0;
  for (const SweepStep& step : r.steps) {
    const PogoResult alone = analyze(ex.at(step.time_s), v.pogo.options);
    expectSameBandRoots(step.result, alone, step.time_s);
    expectSameBandRoots(alone, step.result, step.time_s);
    cold_iterations += alone.fast->fit_iterations;
  }
  // Warm-started from the previous poles, the fit needs one or two relocations per time (the
  // cold order search on this example needs about as few: its first order meets the target).
  EXPECT_LE(r.meanFitIterations(), 2.0) << r.briefReport();
  EXPECT_GE(cold_iterations, static_cast<int>(r.steps.size()));
  // R does not move with time here: after the first time the previous poles' residues alone
  // meet the target (no relocation), and the roots are still the one-time analyses' above.
  for (std::size_t k = 1; k < r.steps.size(); ++k)
    EXPECT_EQ(r.steps[k].fit_iterations, 0) << "t = " << r.steps[k].time_s;
  // Every band root of every time belongs to a tracked mode.
  for (const SweepStep& step : r.steps)
    for (std::size_t i = 0; i < step.result.roots.size(); ++i)
      if (step.result.roots[i].kind == RootKind::kBand) {
        EXPECT_GT(step.mode_of_root[i], 0);
      }
}

/// The default example whose structure stiffens or softens by `share` over 150 s (R is one
/// function: SweepOptions::constant_impedance holds).
SweepResult constantImpedanceSweep(const CoupledProblem& base, const PogoOptions& options,
                                   double share, const std::vector<double>& times) {
  SweepOptions so;
  so.times_s = times;
  so.margins = MarginScope::kNone;
  so.constant_impedance = true;
  return sweep(
      [&base, share](double t) {
        return CoupledProblem(base.mass(), base.damping(),
                              (1.0 + share * t / 150.0) * base.stiffness(), base.dofs(),
                              [&base](Complex s) { return base.impedance(s); });
      },
      options, so);
}

// With R the same at every time the times after the first are continued (no fast method:
// Newton from the predicted roots, the poles of R of the first time, the count at every
// time). Every time still has the band roots of its one-time analysis (which runs the fast
// method), and a structure softened by 40 % brings the roots that the band gains in through
// the count (a time whose count does not match is analysed afresh).
TEST(Sweep, ConstantImpedanceContinuesAndEveryTimeEqualsAOneTimeAnalysis) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const CoupledProblem base = coupledProblem(*v.structure, *v.propulsion);
  const std::vector<double> times = sweepTimes(0.0, 10.0, 150.0);
  for (const double share : {0.4, -0.4}) {
    const SweepResult r = constantImpedanceSweep(base, v.pogo.options, share, times);
    EXPECT_EQ(r.status, PogoStatus::kOk) << r.briefReport();
    EXPECT_EQ(r.continued_steps, static_cast<int>(times.size()) - 1) << share;
    int fresh = 0;
    for (std::size_t k = 0; k < r.steps.size(); ++k) {
      const SweepStep& step = r.steps[k];
      const CoupledProblem at(base.mass(), base.damping(),
                              (1.0 + share * step.time_s / 150.0) * base.stiffness(), base.dofs(),
                              [&base](Complex s) { return base.impedance(s); });
      const PogoResult alone = analyze(at, v.pogo.options);
      expectSameBandRoots(step.result, alone, step.time_s);
      expectSameBandRoots(alone, step.result, step.time_s);
      ASSERT_TRUE(step.result.fast);
      if (!step.result.fast->continued) ++fresh;
      EXPECT_EQ(step.result.exact->completeness.status, CompletenessStatus::kComplete);
    }
    EXPECT_EQ(fresh, 1 + r.continuation_fallbacks) << share;
  }
  // Softened by 40 % the structure brings a seventh root into the band: continued from its
  // place outside the band (the roots out of band are continued too).
  const SweepResult soft = constantImpedanceSweep(base, v.pogo.options, -0.4, times);
  EXPECT_EQ(soft.steps.front().result.bandRootCount(), 6);
  EXPECT_EQ(soft.steps.back().result.bandRootCount(), 7);
}

// A structure that jumps (stiffness x 2.5 from t = 5 s on, as at a stage event) moves every
// root at once: the continued starts miss, the count does not match, and that time is
// analysed afresh; every time still has the band roots of its one-time analysis.
TEST(Sweep, ConstantImpedanceAfterAJumpAnalysesAfresh) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const CoupledProblem base = coupledProblem(*v.structure, *v.propulsion);
  const auto at = [&base](double t) {
    return CoupledProblem(base.mass(), base.damping(), (t < 5.0 ? 1.0 : 2.5) * base.stiffness(),
                          base.dofs(), [&base](Complex s) { return base.impedance(s); });
  };
  SweepOptions so;
  so.times_s = sweepTimes(0.0, 1.0, 10.0);
  so.margins = MarginScope::kNone;
  so.constant_impedance = true;
  const SweepResult r = sweep(at, v.pogo.options, so);
  EXPECT_EQ(r.status, PogoStatus::kOk) << r.briefReport();
  EXPECT_GE(r.continuation_fallbacks, 1) << r.briefReport();
  ASSERT_TRUE(r.steps[5].result.fast);
  EXPECT_FALSE(r.steps[5].result.fast->continued);  // the jump's time: afresh
  for (const SweepStep& step : r.steps) {
    const PogoResult alone = analyze(at(step.time_s), v.pogo.options);
    expectSameBandRoots(step.result, alone, step.time_s);
    expectSameBandRoots(alone, step.result, step.time_s);
  }
}

TEST(Sweep, MarginsAtEveryTimeAndTheFirstGrowingTime) {
  // The crossing case with more coupling and less structural damping. The sweep's margins are
  // those of margins.h at each time (g* < 1 for a growing root), and the first growing time is
  // the first time with a root Re s > 0.
  CrossingCase c;
  c.b_share = 0.3;
  c.zeta = 0.002;
  SweepOptions so;
  so.times_s = sweepTimes(0.0, 1.0, 10.0);
  const SweepResult r = sweep([&c](double t) { return c.at(t); }, PogoOptions{}, so);
  std::optional<double> first;
  for (const SweepStep& step : r.steps) {
    for (std::size_t i = 0; i < step.result.roots.size(); ++i) {
      const Root& root = step.result.roots[i];
      if (root.growing() && !first) first = step.time_s;
      if (root.kind != RootKind::kBand) continue;
      ASSERT_TRUE(step.result.margins[i].has_value());
      const Margin alone = rootMargin(c.at(step.time_s), root.s, PogoOptions{}.band.omegaMax(),
                                      MarginParameter::kGain);
      EXPECT_EQ(step.result.margins[i]->gain.found, alone.found);
      if (alone.found) {
        EXPECT_NEAR(step.result.margins[i]->gain.value, alone.value, 1e-9 * alone.value);
        if (root.growing()) {
          EXPECT_LT(alone.value, 1.0) << step.time_s << " " << root.s;
        }
      }
    }
  }
  EXPECT_EQ(r.first_growth_time_s.has_value(), first.has_value());
  if (first) {
    EXPECT_EQ(*r.first_growth_time_s, *first);
  }
}

}  // namespace
}  // namespace lvstab::pogo

namespace lvstab::pogo {
namespace {

/// The uncoupled crossing of examples/stage1_pogo_sweep.yaml, from an independent computation
/// (tests/model/pogo_sweep_example_test.cpp: the structure's (K, M) eigenvalues against the
/// zeros of the feed system's characteristic function): structure mode 2 meets the feed
/// line's ~30 Hz mode at t = 88.58 s, 30.05 Hz.
constexpr double kExampleCrossingS = 88.58;
constexpr double kExampleCrossingHz = 30.05;

// The shipped scheduled example itself, swept through its crossing: the structure mode 2 and
// the feed mode that cross keep their tracks and names at every time, the tracker's pairing is
// the one the MAC of independent (SVD) null vectors gives, and the coalescence of their
// uncoupled frequencies is reported around the crossing time.
TEST(Sweep, ShippedExampleCrossingKeepsBothNamesAndReportsTheCoalescence) {
  const model::ScheduledVehicle sv =
      model::ScheduledVehicle::load(lvstab::testing::sourcePath("examples/stage1_pogo_sweep.yaml"));
  const auto at = [&sv](double t) { return coupledProblem(sv.at(t)); };
  SweepOptions so;
  so.times_s = sweepTimes(84.0, 0.5, 93.0);
  so.margins = MarginScope::kNone;
  const SweepResult r = sweep(at, resolveOptions(sv.at(so.times_s.front())), so);
  EXPECT_EQ(r.status, PogoStatus::kOk) << r.briefReport();
  const std::size_t crossing_step =
      static_cast<std::size_t>(std::lround((kExampleCrossingS - so.times_s.front()) / 0.5));
  const TrackedMode* structure2 = nullptr;
  const TrackedMode* feed = nullptr;
  for (const TrackedMode& m : r.modes) {
    if (!m.named() || m.points.size() != so.times_s.size()) continue;
    const std::optional<Complex>& u = m.points[crossing_step].uncoupled_s;
    ASSERT_TRUE(u.has_value()) << m.name;
    const double hz = u->imag() / (2 * kPi);
    if (std::abs(hz - kExampleCrossingHz) > 0.05 * kExampleCrossingHz) continue;
    if (m.feed_origin) {
      feed = &m;
    } else if (m.name.find("structure mode 2") != std::string::npos) {
      structure2 = &m;
    }
  }
  ASSERT_NE(structure2, nullptr);
  ASSERT_NE(feed, nullptr);
  // The names stay with the tracks at every time.
  for (const TrackedMode* m : {structure2, feed})
    for (const TrackPoint& p : m->points)
      EXPECT_EQ(r.steps[static_cast<std::size_t>(p.step)].result.roots[p.root_index].origin,
                m->name)
          << p.time_s;
  // The uncoupled frequencies do cross (the structure's rises through the feed mode's).
  const auto uncoupledHz = [](const TrackPoint& p) { return p.uncoupled_s->imag() / (2 * kPi); };
  EXPECT_LT(uncoupledHz(structure2->points.front()), uncoupledHz(feed->points.front()));
  EXPECT_GT(uncoupledHz(structure2->points.back()), uncoupledHz(feed->points.back()));
  // The structure track's uncoupled frequency is the structure's own second elastic mode
  // (undamped (K, M) eigenvalue; modal damping 0.02 lowers the damped one by 0.02 %).
  {
    constexpr double kDampedShare = 1e-3;
    const TrackPoint& q = structure2->points[crossing_step];
    const CoupledProblem p = at(q.time_s);
    const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(p.stiffness(), p.mass());
    const double f2 = std::sqrt(es.eigenvalues()(2)) / (2 * kPi);  // 0: rigid, 1: mode 1
    EXPECT_NEAR(uncoupledHz(q), f2, kDampedShare * f2);
  }
  // Eigenvector continuity at the crossing (independent SVD null vectors): each track's root
  // is more like its own previous root than like the other track's, and MAC >= 0.9 along it.
  constexpr double kContinuousMac = 0.9;
  for (std::size_t k = 1; k < so.times_s.size(); ++k) {
    const double t = so.times_s[k];
    if (std::abs(t - kExampleCrossingS) > 2.5) continue;
    const CoupledProblem now = at(t);
    const CoupledProblem before = at(so.times_s[k - 1]);
    const VectorXcd s_before = nullVector(before, structure2->points[k - 1].root.s);
    const VectorXcd f_before = nullVector(before, feed->points[k - 1].root.s);
    const VectorXcd s_now = nullVector(now, structure2->points[k].root.s);
    const VectorXcd f_now = nullVector(now, feed->points[k].root.s);
    const double along_s = massMac(s_before, s_now, now.mass());
    const double along_f = massMac(f_before, f_now, now.mass());
    EXPECT_GE(along_s, kContinuousMac) << t;
    EXPECT_GE(along_f, kContinuousMac) << t;
    EXPECT_GT(along_s, massMac(s_before, f_now, now.mass())) << t;
    EXPECT_GT(along_f, massMac(f_before, s_now, now.mass())) << t;
  }
  // The coalescence of the two, on the uncoupled frequencies, around the crossing.
  const Coalescence* event = nullptr;
  for (const Coalescence& e : r.coalescences)
    if (e.feed_mode == feed->id && e.structure_mode == structure2->id) event = &e;
  ASSERT_NE(event, nullptr) << r.briefReport();
  EXPECT_LE(event->start_time_s, kExampleCrossingS);
  EXPECT_GE(event->end_time_s, kExampleCrossingS);
  EXPECT_NEAR(event->closest_time_s, kExampleCrossingS, 1.0);
  EXPECT_LE(event->closest_share, 0.05);
  EXPECT_NEAR(event->frequency_hz, kExampleCrossingHz, 0.01 * kExampleCrossingHz);
  RecordProperty("coalescence_closest_time_s", fmt::format("{:.2f}", event->closest_time_s));
  RecordProperty("coupled_share_there", fmt::format("{:.4f}", event->coupled_share));
}

}  // namespace
}  // namespace lvstab::pogo
