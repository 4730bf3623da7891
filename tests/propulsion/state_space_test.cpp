// The time-domain state-space route against the frequency-domain chain: two independent
// algorithms for R(s) and its poles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lvstab/core/numeric.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/propulsion/reader.h"
#include "lvstab/propulsion/state_space.h"
#include "test_support.h"

namespace lvstab::propulsion {
namespace {

using testing::Tolerance;

constexpr double kRoutesAgree = 1e-9;  // relative, R(j omega) by the two routes
constexpr double kPolesAgree = 1e-8;   // relative, |pole| by the two routes

FeedSystem exampleSystem() {
  const std::unique_ptr<io::Document> doc =
      model::openVehicleFile(testing::testDataPath("propulsion/lox_four_engines.yaml"));
  std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nullptr);
  doc->throwIfProblems();
  return std::move(*feed);
}

PumpElement pump(double cb, double gain, double rp, double lp) {
  PumpElement p;
  p.node = "pump";
  p.inlet_area = 0.02;
  p.cavitation_compliance = cb;
  p.gain = gain;
  p.resistance = rp;
  p.inertance = lp;
  p.steady_flow = 0.1;
  return p;
}

// Lumped chains in several orders, with every lumped element kind.
std::vector<FeedSystem> lumpedSystems() {
  std::vector<FeedSystem> out = {exampleSystem()};
  FeedSystemDescription d;
  d.density = 800.0;
  d.engines = 2;
  d.tank = Tank{"tank", 8.0, 6.0, 0.08};
  d.chamber = Chamber{"chamber", 1700.0, 0.04, 1.7, 0.003, 0.0};
  d.feedline = {ComplianceElement{1e-8},  LineElement{4.0, 0.05, 1000.0, 1e5, 2},
                pump(0.0, 0.7, 1e6, 3e4), AccumulatorElement{2e-8, 1e4, 1e5},
                JunctionElement{2},       LineElement{2.0, 0.02, 1100.0, 1e6, 1}};
  out.emplace_back(d);
  d.chamber.time_lag = 0.0;  // resistive chamber
  d.feedline = {LineElement{6.0, 0.05, 1000.0, 2e5, 3}, JunctionElement{2},
                AccumulatorElement{3e-8, 0.0, 5e5},     pump(2e-8, 1.2, 2e6, 0.0),
                AccumulatorElement{1e-8, 0.0, 0.0},     LineElement{1.0, 0.02, 1100.0, 1e6, 2}};
  out.emplace_back(d);
  // Pi-section lines (section: pi): half compliances at both ends of each line.
  const LineElement pi_trunk{6.0, 0.05, 1000.0, 2e5, 3, LineSection::kPi};
  const LineElement pi_branch{1.0, 0.02, 1100.0, 1e6, 2, LineSection::kPi};
  d.feedline = {pi_trunk, JunctionElement{2}, pump(2e-8, 1.2, 2e6, 3e4), pi_branch};
  out.emplace_back(d);
  // Inertive accumulator at the tank outlet: the tank column, the accumulator and the line
  // inertances meet at a node without compliance (an inductor cut set).
  d.engines = 1;
  d.feedline = {AccumulatorElement{1e-8, 1e4, 0.0}, LineElement{3.0, 0.01, 1000.0, 1e5, 1},
                pump(1e-8, 1.0, 1e6, 0.0)};
  out.emplace_back(d);
  return out;
}

::testing::AssertionResult near(const MatrixXcd& a, const MatrixXcd& b, double tol) {
  return testing::matricesNear(Eigen::MatrixXcd(a), Eigen::MatrixXcd(b), tol, Tolerance::kRelative);
}

TEST(StateSpace, SameImpedanceAsTheChainOnTheAxisAndOff) {
  for (const FeedSystem& feed : lumpedSystems()) {
    const StateSpaceResult ss = lumpedStateSpace(feed);
    ASSERT_EQ(ss.status, StateSpaceStatus::kOk) << ss.message;
    EXPECT_EQ(static_cast<std::size_t>(ss.model.A.rows()), ss.model.states.size());
    for (const double f_hz : {0.0, 0.5, 3.0, 11.0, 27.0, 60.0, 140.0}) {
      const Complex s(0.0, radPerSecondFromHz(f_hz));
      EXPECT_TRUE(near(ss.model.evaluate(s), feed.velocityImpedance(s), kRoutesAgree))
          << f_hz << " Hz";
    }
    for (const Complex s : {Complex(-20.0, 300.0), Complex(15.0, -80.0), Complex(3.0, 0.0)}) {
      EXPECT_TRUE(near(ss.model.evaluate(s), feed.velocityImpedance(s), kRoutesAgree)) << s;
    }
  }
}

TEST(StateSpace, FeedthroughOfTheRateIsTheAddedMass) {
  // D1 from the reduced descriptor system vs the leading-order network of the chain.
  for (const FeedSystem& feed : lumpedSystems()) {
    const StateSpaceResult ss = lumpedStateSpace(feed);
    ASSERT_EQ(ss.status, StateSpaceStatus::kOk);
    EXPECT_TRUE(testing::matricesNear(Eigen::MatrixXd(ss.model.D1),
                                      Eigen::MatrixXd(feed.asymptoticAddedMass()), 1e-10,
                                      Tolerance::kRelative));
  }
}

// A pole of R(s) by the chain: complex secant on the seed's eq. 3 denominator from `guess`.
Complex chainPole(const FeedSystem& feed, Complex guess) {
  const auto f = [&](Complex x) { return feed.characteristicFunction(x); };
  Complex x0 = guess * Complex(1.0, 1e-4);
  Complex x1 = guess * Complex(1.0 + 1e-4, 0.0);
  Complex f0 = f(x0), f1 = f(x1);
  for (int it = 0; it < 60 && std::abs(f1) > 0.0 && std::abs(x1 - x0) > 1e-15 * std::abs(x1);
       ++it) {
    const Complex x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = f(x1);
  }
  return x1;
}

TEST(StateSpace, ModesArePolesOfTheChain) {
  for (const FeedSystem& feed : lumpedSystems()) {
    const ModesSummary modes = propulsionModes(feed);
    ASSERT_EQ(modes.status, ModesStatus::kOk) << modes.message;
    ASSERT_FALSE(modes.modes.empty());
    for (const PropulsionMode& m : modes.modes) {
      EXPECT_LT(m.eigenvalue.real(), 0.0) << "a passive feed line with losses is stable";
      EXPECT_NEAR(m.damping_ratio, -m.eigenvalue.real() / std::abs(m.eigenvalue), 1e-15);
      // Poles of R may cancel in R_00 only for modes invisible at the tank outlet; the
      // chains here have none.
      const Complex p = chainPole(feed, m.eigenvalue);
      EXPECT_LT(std::abs(p - m.eigenvalue), kPolesAgree * std::abs(m.eigenvalue))
          << "state-space " << m.eigenvalue << " chain " << p;
    }
    EXPECT_THAT(modes.briefReport(), ::testing::HasSubstr("propulsion-only mode"));
    EXPECT_THAT(modes.fullReport(), ::testing::HasSubstr("zeta"));
  }
}

TEST(StateSpace, ClassicResonanceOfInertanceAndCavitationCompliance) {
  // Lossless suction line + cavitation compliance, blocked pump outlet: one mode at
  // 1 / (2 pi sqrt(L C)) with L = line + tank column, C = C_b + line compliance.
  FeedSystemDescription d;
  d.density = 1000.0;
  d.engines = 1;
  d.tank = Tank{"tank", 5.0, 10.0, 0.01};
  d.chamber = Chamber{"chamber", 1700.0, 0.04, 1.7, 0.0, 0.0};
  d.feedline = {LineElement{10.0, 0.01, 1200.0, 0.0, 1}, pump(1e-8, 1.0, 1e14, 0.0)};
  const FeedSystem feed(d);
  const double l = 1000.0 * 10.0 / 0.01 + 1000.0 * 5.0 / 10.0;
  const double c = 1e-8 + 0.01 * 10.0 / (1000.0 * 1200.0 * 1200.0);
  const ModesSummary modes = propulsionModes(feed);
  ASSERT_EQ(modes.status, ModesStatus::kOk);
  ASSERT_GE(modes.modes.size(), 1u);
  EXPECT_NEAR(modes.modes[0].frequency_hz * kTwoPi * std::sqrt(l * c), 1.0, 1e-6);
}

TEST(StateSpace, StatusesForChainsItCannotRepresent) {
  FeedSystemDescription d;
  d.density = 1000.0;
  d.engines = 1;
  d.tank = Tank{"tank", 5.0, 10.0, 0.01};
  d.chamber = Chamber{"chamber", 1700.0, 0.04, 1.7, 0.002, 0.0};
  d.feedline = {DistributedLineElement{3.0, 0.01, 1000.0, 0.0}, pump(1e-8, 1.0, 1e6, 0.0)};
  EXPECT_EQ(lumpedStateSpace(FeedSystem(d)).status, StateSpaceStatus::kNotLumped);
  EXPECT_EQ(propulsionModes(FeedSystem(d)).status, ModesStatus::kNotLumped);
}

}  // namespace
}  // namespace lvstab::propulsion
