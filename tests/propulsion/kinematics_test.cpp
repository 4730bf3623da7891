// Moving-duct kinematics (kinematics: relative, docs/propulsion.md "Kinematics"): Galilean
// invariance of R(s), a chain solved by hand, the distributed line's inertial pressure
// against many lumped segments, and the seed's equations kept as an option.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "lvstab/core/numeric.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/propulsion/feed_system.h"
#include "lvstab/propulsion/reader.h"
#include "lvstab/propulsion/state_space.h"
#include "test_support.h"

namespace lvstab::propulsion {
namespace {

using testing::Tolerance;

::testing::AssertionResult cnear(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b, double tol) {
  return testing::matricesNear(a, b, tol, Tolerance::kRelative);
}
::testing::AssertionResult rnear(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol) {
  return testing::matricesNear(a, b, tol, Tolerance::kRelative);
}

constexpr double kRho = 1140.0;
// Invariance: max_i |R(j 2 pi f) [1; 1]|_i must fall at least this much per 100x step in f
// (O(s) gives 100x; a constant left at s = 0 gives 1x).
constexpr double kMinimumFallPerDecade2 = 50.0;
constexpr double kInvarianceFrequenciesHz[] = {1e-3, 1e-5, 1e-7};
constexpr double kRoundOff = 1e-10;            // relative, two evaluations of the same formula
constexpr double kStateSpaceAgreement = 1e-9;  // relative, chain against the time domain
constexpr double kLumpingAgreement = 2e-3;     // relative, 4000 segments against the line

double rigidMotionForce(const FeedSystem& feed, double frequency_hz) {
  const MatrixXcd r = feed.velocityImpedance(Complex(0.0, kTwoPi * frequency_hz));
  const Eigen::Matrix<Complex, 4, 1> f = r.col(0) + r.col(1);
  return f.cwiseAbs().maxCoeff();
}

// Returns the smallest fall factor over the 100x steps.
double smallestFall(const FeedSystem& feed) {
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < std::size(kInvarianceFrequenciesHz); ++k) {
    const double hi = rigidMotionForce(feed, kInvarianceFrequenciesHz[k]);
    const double lo = rigidMotionForce(feed, kInvarianceFrequenciesHz[k + 1]);
    smallest = std::min(smallest, hi / lo);
  }
  return smallest;
}

FeedSystem fromFile(const std::filesystem::path& path, std::optional<Kinematics> kinematics) {
  const std::unique_ptr<io::Document> doc = model::openVehicleFile(path);
  std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nullptr);
  doc->throwIfProblems();
  if (!kinematics) return std::move(*feed);
  FeedSystemDescription d = feed->description();
  d.kinematics = *kinematics;
  return FeedSystem(std::move(d));
}

PumpElement pump(double cb, double gain, double rp, double lp, double qs) {
  PumpElement p;
  p.node = "pump";
  p.inlet_area = 0.02;
  p.cavitation_compliance = cb;
  p.gain = gain;
  p.resistance = rp;
  p.inertance = lp;
  p.steady_flow = qs;
  return p;
}

FeedSystemDescription baseDescription() {
  FeedSystemDescription d;
  d.density = kRho;
  d.engines = 1;
  d.tank = Tank{"tank", 10.0, 8.0, 0.1};
  d.chamber = Chamber{"chamber", 1800.0, 0.05, 1.8, 0.002, 0.0};
  return d;
}

// A random chain: lines (lumped or distributed, areas that change), compliances,
// accumulators, junctions before the pump, a pump, lines after it; each element on the
// tank or the pump node at random.
FeedSystemDescription randomChain(std::mt19937& rng, bool lumped) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto between = [&](double lo, double hi) { return lo * std::pow(hi / lo, unit(rng)); };
  FeedSystemDescription d = baseDescription();
  d.engines = 1;
  const int before = 2 + static_cast<int>(unit(rng) * 4.0);
  const int after = 1 + static_cast<int>(unit(rng) * 2.0);
  const auto randomDuct = [&]() -> Element {
    const double choice = unit(rng);
    if (choice < 0.4 || (lumped && choice < 0.6)) {
      return LineElement{between(0.5, 12.0), between(0.01, 0.15), between(800.0, 1300.0),
                         between(1e4, 1e6), 1 + static_cast<int>(unit(rng) * 4.0)};
    }
    if (choice < 0.6) {
      return DistributedLineElement{between(0.5, 12.0), between(0.01, 0.15), between(800.0, 1300.0),
                                    between(1e4, 1e6)};
    }
    if (choice < 0.8) return ComplianceElement{between(1e-9, 1e-7)};
    return AccumulatorElement{between(1e-8, 1e-7), 2e4 * unit(rng), 1e6 * unit(rng)};
  };
  for (int i = 0; i < before; ++i) d.feedline.push_back(randomDuct());
  if (unit(rng) < 0.5) {
    d.feedline.emplace_back(JunctionElement{2});
    d.engines = 2;
  }
  d.feedline.emplace_back(pump(between(1e-9, 2e-8), between(0.2, 1.5), between(1e5, 3e6),
                               5e4 * unit(rng), between(0.02, 0.2)));
  for (int i = 0; i < after; ++i) d.feedline.push_back(randomDuct());
  for (std::size_t i = 0; i < d.feedline.size(); ++i) {
    d.element_nodes.emplace_back(unit(rng) < 0.3 ? (unit(rng) < 0.5 ? "tank" : "pump") : "");
  }
  return d;
}

TEST(Kinematics, ShippedExamplesAreGalileanInvariant) {
  for (const char* name :
       {"examples/stage1_60s.yaml", "examples/stage1_60s_distributed.yaml",
        "examples/stage1_60s_unstable.yaml", "tests/data/propulsion/lox_four_engines.yaml"}) {
    const FeedSystem relative = fromFile(testing::sourcePath(name), std::nullopt);
    EXPECT_EQ(relative.kinematics(), Kinematics::kRelative) << name << ": the default";
    EXPECT_GE(smallestFall(relative), kMinimumFallPerDecade2) << name;
    // The seed's equations leave a constant force at s = 0 (the test can fail).
    const FeedSystem seed = fromFile(testing::sourcePath(name), Kinematics::kSeed);
    EXPECT_LT(smallestFall(seed), 2.0) << name;
  }
}

TEST(Kinematics, RandomChainsAreGalileanInvariant) {
  std::mt19937 rng(10101);
  for (int trial = 0; trial < 40; ++trial) {
    const FeedSystem feed(randomChain(rng, trial % 2 == 0));
    EXPECT_GE(smallestFall(feed), kMinimumFallPerDecade2) << "trial " << trial;
  }
}

// The time-domain route follows the same kinematics: on random lumped chains with nodes
// the chain's R(s) equals C (sI - A)^-1 B + D + s D1, and D1 is the analytic added mass.
TEST(Kinematics, StateSpaceFollowsTheSameKinematics) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 20; ++trial) {
    const FeedSystem feed(randomChain(rng, true));
    ASSERT_TRUE(feed.isLumped());
    const StateSpaceResult ss = lumpedStateSpace(feed);
    ASSERT_EQ(ss.status, StateSpaceStatus::kOk) << ss.message;
    for (const Complex s : {Complex(0.0, 30.0), Complex(-4.0, 410.0), Complex(12.0, -95.0)}) {
      EXPECT_TRUE(cnear(ss.model.evaluate(s), feed.velocityImpedance(s), kStateSpaceAgreement))
          << "trial " << trial << " s = " << s;
    }
    EXPECT_TRUE(rnear(ss.model.D1, feed.asymptoticAddedMass(), kStateSpaceAgreement))
        << "trial " << trial;
  }
}

// Line (tank node) -> junction (3) -> pump (pump node) -> chamber, solved by hand from the
// moving-duct equations: p1 = s rho h xT - s rho h q1 / A_T (relative outflow q1);
// p_a = p1 - (R + sL) q1 + s rho l xT, q_a = q1 - sC p_a; q_b = q_a / 3; the joint into the
// pump q_in = q_b + A_p (xP - xT); q_o = q_in - s C_b p_a, (1+m) p_a - Z_p q_o = Z_c q_o;
// F1 = rho h s q1, F2 = A_1 p1, F3 = 3 (-A_p p_a - 2 rho Q_s q_in / A_p), F4 = 3 A_t C_f Z_c q_o.
TEST(Kinematics, MinimalChainByHand) {
  FeedSystemDescription d = baseDescription();
  d.engines = 3;
  const double l = 6.0, a = 0.08, wave = 1000.0, r = 2e5;
  d.feedline = {LineElement{l, a, wave, r, 1}, JunctionElement{3}, pump(2e-8, 0.8, 1e6, 2e4, 0.1)};
  const FeedSystem feed(d);
  const PumpElement& p = std::get<PumpElement>(d.feedline[2]);
  const double h = 10.0, at = 8.0, a1 = 0.1;
  const double big_l = kRho * l / a, big_c = a * l / (kRho * wave * wave);
  for (const Complex s : {Complex(-2.0, 180.0), Complex(0.5, 20.0), Complex(0.0, 600.0)}) {
    const Complex zp = p.resistance + s * p.inertance;
    const Complex zc = kRho * 1800.0 / (0.05 * (1.0 + 0.002 * s));
    const MatrixXcd got = feed.velocityImpedance(s);
    for (int col = 0; col < 2; ++col) {
      const double xt = col == 0 ? 1.0 : 0.0, xp = col == 1 ? 1.0 : 0.0;
      struct State {
        Complex p1, p_a, q_in, q_o, residual;
      };
      const auto chain = [&](Complex q1) {
        State st;
        st.p1 = s * kRho * h * xt - s * kRho * h * q1 / at;
        st.p_a = st.p1 - (r + s * big_l) * q1 + s * kRho * l * xt;
        const Complex q_a = q1 - s * big_c * st.p_a;
        st.q_in = q_a / 3.0 + p.inlet_area * (xp - xt);
        st.q_o = st.q_in - s * p.cavitation_compliance * st.p_a;
        st.residual = (1.0 + p.gain) * st.p_a - (zp + zc) * st.q_o;
        return st;
      };
      // The residual is affine in q1: one secant step is exact.
      const Complex f0 = chain(0.0).residual, f1 = chain(1.0).residual;
      const Complex q1 = -f0 / (f1 - f0);
      const State st = chain(q1);
      Eigen::Matrix<Complex, 4, 1> f;
      f << kRho * h * s * q1, a1 * st.p1,
          3.0 * (-p.inlet_area * st.p_a - 2.0 * kRho * p.steady_flow * st.q_in / p.inlet_area),
          3.0 * 0.05 * 1.8 * zc * st.q_o;
      EXPECT_TRUE(cnear(got.col(col), f, kRoundOff)) << "s = " << s << " column " << col;
    }
  }
}

// The distributed line's inertial pressure (particular solution q = s rho l / (R + sL) xdot)
// against a lumped line of many segments, each with its own s rho (l/n) xdot.
TEST(Kinematics, DistributedLineInertialPressureMatchesManySegments) {
  FeedSystemDescription lumped = baseDescription();
  FeedSystemDescription distributed = baseDescription();
  const double l = 12.0, a = 0.13, wave = 900.0, r = 1.5e5;
  lumped.feedline = {LineElement{l, a, wave, r, 4000}, pump(1e-8, 1.1, 2.5e6, 5e4, 0.14),
                     LineElement{2.0, 0.02, 1100.0, 1.2e7, 1}};
  distributed.feedline = {DistributedLineElement{l, a, wave, r}, pump(1e-8, 1.1, 2.5e6, 5e4, 0.14),
                          LineElement{2.0, 0.02, 1100.0, 1.2e7, 1}};
  // Move the suction line with the pump node: its inertial pressure and both joints.
  lumped.element_nodes = {"pump", "", ""};
  distributed.element_nodes = {"pump", "", ""};
  const FeedSystem fl(lumped), fd(distributed);
  for (const Complex s : {Complex(0.0, 2.0 * kTwoPi), Complex(-3.0, 45.0 * kTwoPi)}) {
    EXPECT_TRUE(cnear(fl.velocityImpedance(s), fd.velocityImpedance(s), kLumpingAgreement)) << s;
  }
}

// A node named on an element is a velocity column: the tank's, the pump's, or its own; with
// the structure's node order given, a node outside it is an error.
TEST(Kinematics, ElementNodeIsAVelocityColumn) {
  FeedSystemDescription d = baseDescription();
  d.feedline = {LineElement{3.0, 0.05, 1000.0, 1e5, 1}, pump(1e-8, 1.0, 1e6, 0.0, 0.1)};
  d.element_nodes = {"aft_skirt", ""};
  const FeedSystem third(d);
  EXPECT_EQ(third.velocityColumns(), 3);
  EXPECT_EQ(third.elementNode(0), "aft_skirt");
  EXPECT_EQ(third.elementMotion(0).column, 2);
  EXPECT_EQ(third.velocityImpedance(Complex(0.0, 10.0)).cols(), 3);
  d.node_order = {"tank", "pump", "chamber"};
  try {
    const FeedSystem feed(d);
    FAIL() << "expected an InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("node 'aft_skirt' is not a node of the structure"),
              std::string::npos)
        << error.what();
  }
  d.node_order.clear();
  d.element_nodes = {"pump", ""};
  const FeedSystem moved(d);
  EXPECT_EQ(moved.elementNode(0), "pump");
  EXPECT_EQ(moved.elementMotion(0).joint_area, 0.05);  // the line's inlet area
  EXPECT_EQ(moved.elementMotion(1).joint_area, 0.0);   // already on the pump node
  d.element_nodes.clear();
  const FeedSystem by_rule(d);
  EXPECT_EQ(by_rule.elementNode(0), "tank");
  EXPECT_EQ(by_rule.elementMotion(1).joint_area, 0.02);  // the pump inlet A_p
}

// The seed option keeps the paper's equations: F1 = rho h s (q1 + A1 xT) with the absolute
// flow and p1 = s rho h (1 - A1/AT) xT - ...; a lone pump on a tank reproduces the seed's
// hand formula where relative kinematics differs.
TEST(Kinematics, SeedOptionDiffersOnlyWhereThePhysicsSays) {
  FeedSystemDescription d = baseDescription();
  d.feedline = {pump(1e-8, 1.0, 1e6, 1e4, 0.0)};  // Q_s = 0: no momentum term
  d.kinematics = Kinematics::kSeed;
  const FeedSystem seed(d);
  d.kinematics = Kinematics::kRelative;
  const FeedSystem relative(d);
  // With a lone pump at the tank outlet, the pump column (xT = 0) is the same in both: the
  // pump injects A_p xP in the seed, the joint A_p (xP - xT) in the relative form.
  const Complex s(-1.0, 150.0);
  EXPECT_TRUE(
      cnear(seed.velocityImpedance(s).col(1), relative.velocityImpedance(s).col(1), kRoundOff));
  // The tank column differs (the seed misses the joint's -A_p xT).
  EXPECT_FALSE(cnear(seed.velocityImpedance(s).col(0), relative.velocityImpedance(s).col(0), 1e-3));
}

// The relative kinematics' terms (KinematicsTerms), switched back to the seed's form one at a
// time for the breakdown of docs/pogo.md: with none of them, kRelative is kSeed exactly, and
// the time-domain route follows every subset (the seed's equations included).
std::vector<KinematicsTerms> eachTermAlone() {
  std::vector<KinematicsTerms> out(4, KinematicsTerms::none());
  out[0].tank_outlet = true;
  out[1].inertial_pressure = true;
  out[2].node_joints = true;
  out[3].pump_momentum = true;
  return out;
}

TEST(Kinematics, NoRelativeTermIsTheSeed) {
  std::mt19937 rng(2024);
  std::vector<FeedSystemDescription> chains;
  for (const char* name : {"examples/stage1_60s.yaml", "examples/stage1_60s_distributed.yaml"}) {
    chains.push_back(fromFile(testing::sourcePath(name), std::nullopt).description());
  }
  for (int trial = 0; trial < 10; ++trial) chains.push_back(randomChain(rng, trial % 2 == 0));
  for (FeedSystemDescription d : chains) {
    d.kinematics = Kinematics::kSeed;
    const FeedSystem seed(d);
    d.kinematics = Kinematics::kRelative;
    d.relative_terms = KinematicsTerms::none();
    const FeedSystem none(d);
    EXPECT_EQ(none.kinematicsTerms(), KinematicsTerms::none());
    for (const Complex s : {Complex(0.0, 40.0), Complex(-3.0, 300.0)}) {
      EXPECT_TRUE(cnear(none.velocityImpedance(s), seed.velocityImpedance(s), kRoundOff)) << s;
    }
    if (seed.isLumped()) {
      EXPECT_TRUE(rnear(none.asymptoticAddedMass(), seed.asymptoticAddedMass(), kRoundOff));
    }
  }
}

TEST(Kinematics, StateSpaceFollowsEachTermAndTheSeed) {
  std::mt19937 rng(4242);
  std::vector<KinematicsTerms> subsets = eachTermAlone();
  subsets.push_back(KinematicsTerms::none());
  for (int trial = 0; trial < 10; ++trial) {
    FeedSystemDescription d = randomChain(rng, true);
    for (std::size_t k = 0; k <= subsets.size(); ++k) {
      d.kinematics = k == subsets.size() ? Kinematics::kSeed : Kinematics::kRelative;
      if (k < subsets.size()) d.relative_terms = subsets[k];
      const FeedSystem feed(d);
      const StateSpaceResult ss = lumpedStateSpace(feed);
      ASSERT_EQ(ss.status, StateSpaceStatus::kOk) << ss.message;
      for (const Complex s : {Complex(0.0, 30.0), Complex(-4.0, 410.0)}) {
        EXPECT_TRUE(cnear(ss.model.evaluate(s), feed.velocityImpedance(s), kStateSpaceAgreement))
            << "trial " << trial << " subset " << k << " s = " << s;
      }
      EXPECT_TRUE(rnear(ss.model.D1, feed.asymptoticAddedMass(), kStateSpaceAgreement))
          << "trial " << trial << " subset " << k;
    }
  }
}

}  // namespace
}  // namespace lvstab::propulsion
