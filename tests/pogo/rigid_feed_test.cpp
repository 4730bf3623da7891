// A rigid vehicle (one mass) carrying a feed system: det T(s) = s (m s - sum R(s)), with the
// tank, pump and thrust on the one DOF. Under kinematics: relative sum R(s) = O(s) (Galilean
// invariance), so s = 0 is a double root in closed form: both rigid roots are exactly 0 and
// the fast method must find them within its round-off. Under kinematics: seed sum R(0) != 0
// and a spurious real root s* = sum R(s*) / m appears.
#include <gtest/gtest.h>

#include <algorithm>

#include "lvstab/core/numeric.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/propulsion/feed_system.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

using propulsion::FeedSystem;
using propulsion::FeedSystemDescription;

constexpr double kFmaxHz = 60.0;
// Near-zero tolerance of the verdict, relative to the band: |s| < 1e-6 2 pi fmax.
constexpr double kNearZeroRelative = 1e-6;
constexpr double kSpuriousRootResidual = 1e-4;  // relative to m |s*|: fit-level accuracy

FeedSystemDescription feedDescription() {
  FeedSystemDescription d;
  d.density = 1140.0;
  d.engines = 4;
  d.tank = propulsion::Tank{"vehicle", 10.5, 9.1, 0.13};
  d.chamber = propulsion::Chamber{"vehicle", 1780.0, 0.07, 1.8, 0.002, 0.0};
  propulsion::PumpElement pump;
  pump.node = "vehicle";
  pump.inlet_area = 0.03;
  pump.cavitation_compliance = 1e-8;
  pump.gain = 1.1;
  pump.resistance = 2.5e6;
  pump.inertance = 5e4;
  pump.steady_flow = 0.14;
  d.feedline = {propulsion::LineElement{12.0, 0.13, 900.0, 1.5e5, 4},
                propulsion::JunctionElement{4},
                propulsion::LineElement{3.0, 0.03, 1050.0, 6e5, 1},
                propulsion::AccumulatorElement{5e-8, 1.5e4, 8e5},
                pump,
                propulsion::LineElement{2.0, 0.02, 1100.0, 1.2e7, 1}};
  return d;
}

CoupledProblem rigidProblem(const FeedSystem& feed, double mass_kg) {
  return CoupledProblem(MatrixXd::Constant(1, 1, mass_kg), MatrixXd::Zero(1, 1),
                        MatrixXd::Zero(1, 1), CouplingDofs{0, 0, 0},
                        [&feed](Complex s) { return feed.velocityImpedance(s); });
}

Complex sumR(const FeedSystem& feed, Complex s) { return feed.velocityImpedance(s).sum(); }

std::vector<Complex> rootsNearZero(const FastResult& fast, double radius) {
  std::vector<Complex> near;
  for (const Complex& z : fast.eigenvalues) {
    if (std::abs(z) < radius) near.push_back(z);
  }
  return near;
}

TEST(RigidPlusFeed, RelativeKinematicsGivesADoubleRootAtZero) {
  const FeedSystem feed(feedDescription());
  const double mass = 2.5e5;  // kg, more than the liquid (108.9 t in the tank)
  // The closed form needs sum R(s) = O(s): sum R(eps) / eps stays bounded as eps -> 0.
  const Complex g3 = sumR(feed, Complex(0.0, 1e-3)) / Complex(0.0, 1e-3);
  const Complex g6 = sumR(feed, Complex(0.0, 1e-6)) / Complex(0.0, 1e-6);
  EXPECT_LT(std::abs(g6 - g3), 1e-2 * std::abs(g3)) << g3 << " " << g6;
  Band band;
  band.fmin_hz = 1.0;
  band.fmax_hz = kFmaxHz;
  const FastResult fast = solveFast(rigidProblem(feed, mass), band, FastOptions{});
  ASSERT_EQ(fast.status, FastStatus::kOk) << fast.briefReport();
  const double radius = kNearZeroRelative * kTwoPi * kFmaxHz;
  const std::vector<Complex> near = rootsNearZero(fast, radius);
  // The double root at 0 (the fit of R/s may add a third eigenvalue there, never a
  // positive one).
  EXPECT_GE(near.size(), 2u) << fast.briefReport();
  // Nothing else is close to zero: the next root is a feed mode, far away.
  for (const Complex& z : fast.eigenvalues) {
    if (std::abs(z) >= radius) {
      EXPECT_GT(std::abs(z), 1.0) << z;
    }
  }
}

TEST(RigidPlusFeed, SeedKinematicsGivesASpuriousRealRoot) {
  FeedSystemDescription d = feedDescription();
  d.kinematics = propulsion::Kinematics::kSeed;
  const FeedSystem feed(d);
  const double mass = 2.5e5;
  EXPECT_GT(std::abs(sumR(feed, Complex(0.0, 1e-7))), 1e3);  // N s/m left at s = 0
  Band band;
  band.fmin_hz = 1.0;
  band.fmax_hz = kFmaxHz;
  const FastResult fast = solveFast(rigidProblem(feed, mass), band, FastOptions{});
  ASSERT_EQ(fast.status, FastStatus::kOk) << fast.briefReport();
  // The spurious root: real, away from zero, and a root of m s - sum R(s).
  const auto spurious =
      std::max_element(fast.eigenvalues.begin(), fast.eigenvalues.end(), [](Complex a, Complex b) {
        const auto key = [](Complex z) { return std::abs(z) < 1.0 ? std::abs(z) : 0.0; };
        return key(a) < key(b);
      });
  ASSERT_NE(spurious, fast.eigenvalues.end());
  const Complex s = *spurious;
  EXPECT_GT(std::abs(s), 1e-3) << s;
  EXPECT_LT(std::abs(mass * s - sumR(feed, s)), kSpuriousRootResidual * mass * std::abs(s)) << s;
}

}  // namespace
}  // namespace lvstab::pogo
