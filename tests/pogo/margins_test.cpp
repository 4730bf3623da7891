// Stability margins of POGO roots against closed forms (a 1-DOF structure with a one-mode
// feed line) and against an independent re-analysis of the scaled problem.
#include "lvstab/pogo/margins.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/vehicle.h"
#include "pogo/margins_internal.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kPi = std::numbers::pi;

// m x'' + c x' + k x = s R(s) x with R(s) = r s / (s^2 + 2 zp wp s + wp^2): one structural
// mode coupled to one feed mode through every entry of L_sp R L_qs on the single DOF.
struct OneDof {
  double m = 1.0, k = std::pow(2 * kPi * 10.0, 2), c = 2 * 0.02 * 2 * kPi * 10.0;
  double wp = 2 * kPi * 12.0, zp = 0.05, r = 0.0;

  [[nodiscard]] Complex coupling(Complex s) const {
    return r * s / (s * s + 2 * zp * wp * s + wp * wp);
  }
  [[nodiscard]] CoupledProblem problem() const {
    MatrixXd mm(1, 1), cc(1, 1), kk(1, 1);
    mm << m;
    cc << c;
    kk << k;
    const OneDof self = *this;
    // Only entry (1,1) of R is non-zero; every coupling DOF is the single DOF.
    return CoupledProblem(mm, cc, kk, CouplingDofs{0, 0, 0}, [self](Complex s) {
      MatrixXcd rr = MatrixXcd::Zero(4, 2);
      rr(0, 0) = self.coupling(s);
      return rr;
    });
  }
  /// Roots of (m s^2 + c s + k)(s^2 + 2 zp wp s + wp^2) - g e^{j phi} r s^2 = 0.
  [[nodiscard]] std::vector<Complex> roots(Complex factor) const {
    const Complex a4 = m, a3 = m * 2 * zp * wp + c,
                  a2 = m * wp * wp + c * 2 * zp * wp + k - factor * r;
    const Complex a1 = c * wp * wp + k * 2 * zp * wp, a0 = k * wp * wp;
    Eigen::Matrix4cd companion = Eigen::Matrix4cd::Zero();
    companion(0, 0) = -a3 / a4;
    companion(0, 1) = -a2 / a4;
    companion(0, 2) = -a1 / a4;
    companion(0, 3) = -a0 / a4;
    companion(1, 0) = companion(2, 1) = companion(3, 2) = 1.0;
    const Eigen::ComplexEigenSolver<Eigen::Matrix4cd> es(companion);
    std::vector<Complex> out;
    for (int i = 0; i < 4; ++i) out.push_back(es.eigenvalues()(i));
    return out;
  }
};

Complex structuralRoot(const OneDof& d) {
  Complex best(0.0);
  for (const Complex z : d.roots(1.0))
    if (z.imag() > 0 &&
        std::abs(std::abs(z) - 2 * kPi * 10.0) < std::abs(std::abs(best) - 2 * kPi * 10.0))
      best = z;
  return best;
}

TEST(Margins, GainMarginOfOneDofMatchesTheClosedFormBoundary) {
  OneDof d;
  // Neutral frequency from Im[(k - m w^2 + j c w) D(jw)] = 0 and the gain from the real part.
  const double w2 = (d.c * d.wp * d.wp + 2 * d.zp * d.wp * d.k) / (d.c + 2 * d.zp * d.wp * d.m);
  const double numerator = 2 * d.zp * d.wp * d.c * w2 - (d.k - d.m * w2) * (d.wp * d.wp - w2);
  d.r = numerator / (2.0 * w2);  // makes the closed-form neutral gain exactly 2
  const double g_exact = numerator / (d.r * w2);
  const CoupledProblem p = d.problem();
  const Margin m = rootMargin(p, structuralRoot(d), 2 * kPi * 60.0, MarginParameter::kGain);
  ASSERT_TRUE(m.found) << m.message;
  constexpr double kTolerance = 1e-6;
  EXPECT_NEAR(m.value, g_exact, kTolerance * g_exact);
  EXPECT_NEAR(m.neutral_frequency_hz, std::sqrt(w2) / (2 * kPi), kTolerance * std::sqrt(w2));
  // The polynomial with that gain has a root on the axis at that frequency.
  double closest = 1e300;
  for (const Complex z : d.roots(m.value))
    closest = std::min(closest, std::abs(z.real()) / std::abs(z));
  EXPECT_LT(closest, 1e-9);
}

TEST(Margins, PhaseMarginOfOneDofMatchesTheClosedFormBoundary) {
  OneDof d;
  d.r = 0.3 * d.m * d.wp * d.wp;
  const CoupledProblem p = d.problem();
  const Margin m = rootMargin(p, structuralRoot(d), 2 * kPi * 60.0, MarginParameter::kPhase);
  ASSERT_TRUE(m.found) << m.message;
  // Closed form at the reported frequency: e^{j phi} = -(k - m w^2 + j c w) D(jw) / (r w^2),
  // and its modulus is 1 there.
  const double w = 2 * kPi * m.neutral_frequency_hz;
  const Complex den(d.wp * d.wp - w * w, 2 * d.zp * d.wp * w);
  const Complex e = -Complex(d.k - d.m * w * w, d.c * w) * den / (d.r * w * w);
  constexpr double kTolerance = 1e-6;
  EXPECT_NEAR(std::abs(e), 1.0, kTolerance);
  EXPECT_NEAR(std::remainder(std::arg(e) - m.value, 2 * kPi), 0.0, kTolerance);
  double closest = 1e300;
  for (const Complex z : d.roots(std::polar(1.0, m.value)))
    closest = std::min(closest, std::abs(z.real()) / std::abs(z));
  EXPECT_LT(closest, 1e-9);
}

// Too weak a coupling for any rotation to neutralize the structural root: a neutral root at
// s = j w needs |(k - m w^2 + j c w) D(j w)| = r w^2, and the left side is at least
// (c w)(2 zp wp w) for every w. With r = half of c 2 zp wp there is no phi: "none", an answer.
TEST(Margins, NoRotationNeutralizesAWeaklyCoupledRootAndThatIsAnAnswer) {
  OneDof d;
  d.r = 0.5 * d.c * 2 * d.zp * d.wp;
  const Margin m =
      rootMargin(d.problem(), structuralRoot(d), 2 * kPi * 60.0, MarginParameter::kPhase);
  EXPECT_FALSE(m.found) << m.value;
  EXPECT_TRUE(m.beyond_limit) << m.message;
  EXPECT_NE(m.message.find("keeps its sign"), std::string::npos) << m.message;
}

struct Example {
  model::Vehicle vehicle;
  CoupledProblem problem;
};

Example loadExample(const std::string& name) {
  model::Vehicle v = model::loadVehicle(lvstab::testing::sourcePath("examples/" + name));
  CoupledProblem p = coupledProblem(*v.structure, *v.propulsion);
  return {std::move(v), std::move(p)};
}

/// Is there a root of the (independently re-analysed) problem on the axis near f_hz?
bool neutralRootNear(const CoupledProblem& problem, double f_hz) {
  PogoOptions o;
  o.band.fmin_hz = 1.0;
  o.band.fmax_hz = 70.0;
  const PogoResult r = analyze(problem, o);
  for (const Root& root : r.roots) {
    if (std::abs(root.frequencyHz() - f_hz) < 1e-3 * f_hz &&
        std::abs(root.s.real()) < 1e-9 * std::abs(root.s))
      return true;
  }
  return false;
}

TEST(Margins, UnstableExampleGrowingRootsHaveGainBelowOneAndScalingMakesThemNeutral) {
  const Example ex = loadExample("stage1_60s_unstable.yaml");
  const PogoResult r = analyze(ex.problem, PogoOptions{});
  const double omega_ref = PogoOptions{}.band.omegaMax();
  int growing = 0;
  for (const Root& root : r.roots) {
    // Every oscillatory root found (in the band and the one just above it at 61 Hz).
    if (root.kind != RootKind::kBand && root.kind != RootKind::kOutsideBand) continue;
    if (root.frequencyHz() > 65.0) continue;
    const Margin g = rootMargin(ex.problem, root.s, omega_ref, MarginParameter::kGain);
    if (!root.stable()) {
      ++growing;
      ASSERT_TRUE(g.found) << g.message;
      EXPECT_LT(g.value, 1.0);
      const double gain = g.value;
      const CoupledProblem scaled = ex.problem.withImpedance(
          [&ex, gain](Complex s) { return (gain * ex.problem.impedance(s)).eval(); });
      EXPECT_TRUE(neutralRootNear(scaled, g.neutral_frequency_hz)) << "root " << root.s;
      const Margin c = rootMargin(ex.problem, root.s, omega_ref, MarginParameter::kDamping);
      ASSERT_TRUE(c.found) << c.message;
      EXPECT_GT(c.value, 1.0);
      const CoupledProblem damped(ex.problem.mass(), c.value * ex.problem.damping(),
                                  ex.problem.stiffness(), ex.problem.dofs(),
                                  [&ex](Complex s) { return ex.problem.impedance(s); });
      EXPECT_TRUE(neutralRootNear(damped, c.neutral_frequency_hz)) << "root " << root.s;
    } else if (g.found) {
      EXPECT_GT(g.value, 1.0) << "root " << root.s;
    }
  }
  EXPECT_EQ(growing, 2);
}

// Every band root of the one-time examples gets each margin or the answer that there is none
// (the walk covered its whole range): never a root lost on the way.
TEST(Margins, EveryBandRootOfTheExamplesGetsAMarginOrAStatedReason) {
  for (const std::string name :
       {"stage1_60s.yaml", "stage1_60s_distributed.yaml", "stage1_60s_unstable.yaml"}) {
    const Example ex = loadExample(name);
    const PogoResult r = analyze(ex.problem, PogoOptions{});
    for (std::size_t i = 0; i < r.roots.size(); ++i) {
      if (r.roots[i].kind != RootKind::kBand) continue;
      ASSERT_TRUE(r.margins[i].has_value()) << name << " " << r.roots[i].s;
      for (const Margin* m : {&r.margins[i]->gain, &r.margins[i]->phase, &r.margins[i]->damping}) {
        EXPECT_TRUE(m->found || m->beyond_limit)
            << name << " " << r.roots[i].s << " " << toString(m->parameter) << ": " << m->message;
      }
    }
  }
}

}  // namespace
}  // namespace lvstab::pogo

namespace lvstab::pogo {
namespace {

// A structural mode (10 Hz) and a feed mode (10.4 Hz) close in frequency: continuation to
// zero coupling gives each coupled root its own origin, and the same origin as following the
// roots of the quartic (m s^2 + c s + k)(s^2 + 2 zp wp s + wp^2) - g r s^2 with g from 1 to 0
// by nearest-root matching at small steps (an independent continuation).
TEST(Naming, CrossingStructuralAndFeedModesKeepTheirIdentity) {
  OneDof d;
  d.wp = 2 * kPi * 10.4;
  d.r = 0.05 * d.m * d.wp * d.wp;
  const CoupledProblem p = d.problem();
  std::vector<Root> roots;
  for (const Complex z : d.roots(1.0)) {
    if (z.imag() <= 0.0) continue;
    Root root;
    root.s = z;
    roots.push_back(root);
  }
  ASSERT_EQ(roots.size(), 2u);
  const Complex pole(-d.zp * d.wp, d.wp * std::sqrt(1 - d.zp * d.zp));
  nameByContinuation(p, {pole, std::conj(pole)}, 2 * kPi * 60.0, roots);
  // The polynomial's own continuation.
  for (const Root& root : roots) {
    Complex z = root.s;
    for (double g = 1.0; g > 1e-6; g *= 0.98) {
      Complex best = z;
      double distance = 1e300;
      for (const Complex w : d.roots(g)) {
        if (std::abs(w - z) < distance) {
          distance = std::abs(w - z);
          best = w;
        }
      }
      z = best;
    }
    const bool to_feed = std::abs(z - pole) <
                         std::abs(z - Complex(-d.c / (2 * d.m),
                                              std::sqrt(d.k / d.m - std::pow(d.c / (2 * d.m), 2))));
    ASSERT_FALSE(root.origin.empty());
    EXPECT_EQ(root.feed_origin, to_feed) << root.s << " -> " << root.origin;
  }
  EXPECT_NE(roots[0].feed_origin, roots[1].feed_origin);
}

// The default example with its old 4-segment suction line: the 55 Hz root the verdict used to
// name is a feed mode (it starts at the feed system's own 55 Hz mode), and every root of the
// shipped examples that the apparent mass calls all-structure continues from a structural mode.
TEST(Naming, TheOld55HzRootIsAFeedModeAndStructuralRootsAreNamedByTheirModes) {
  std::ifstream in(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string old = text.str();
  const std::size_t at = old.find("segments: auto");
  ASSERT_NE(at, std::string::npos);
  old.replace(at, std::string("segments: auto").size(), "segments: 4");
  const model::Vehicle v = model::loadVehicleText(old, "stage1_60s_4_segments.yaml");
  const PogoResult r = analyze(coupledProblem(*v.structure, *v.propulsion), PogoOptions{});
  bool found = false;
  for (const Root& root : r.roots) {
    if (root.kind != RootKind::kBand || std::abs(root.frequencyHz() - 55.6) > 0.5) continue;
    found = true;
    EXPECT_TRUE(root.feed_origin) << root.origin;
    EXPECT_NEAR(root.origin_s.imag() / (2 * kPi), 55.25, 0.1) << root.origin;
  }
  EXPECT_TRUE(found);
  for (const std::string name :
       {"stage1_60s.yaml", "stage1_60s_distributed.yaml", "stage1_60s_unstable.yaml"}) {
    const Example ex = loadExample(name);
    for (const Root& root : analyze(ex.problem, PogoOptions{}).roots) {
      if (root.kind != RootKind::kBand || root.structure_share < 0.95) continue;
      EXPECT_FALSE(root.feed_origin) << name << ": " << root.s << " " << root.origin;
      EXPECT_NE(root.origin.find("structure mode"), std::string::npos) << name;
    }
  }
}

}  // namespace
}  // namespace lvstab::pogo
