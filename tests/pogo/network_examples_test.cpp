// lvstab pogo — the shipped propulsion-network examples (issue 11): they are general networks,
// the frequency-domain R(s) of each equals its independent state-space route, and the fast
// method's R from that state space (state_space_fit.h) is R. (Exact complete and fast vs exact
// to 1e-6: examples_test.cpp.)
#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "lvstab/core/numeric.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/state_space_fit.h"
#include "lvstab/propulsion/network.h"
#include "lvstab/propulsion/state_space.h"
#include "pogo/state_space_fit_internal.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kStateSpaceAgreement = 1e-9;  // issue 11: frequency domain vs state space
/// The fast method's pole-residue form of the state space against the frequency-domain R(s),
/// at points other than its own checks (relative to ||R||).
constexpr double kStateSpaceFitVsR = 1e-9;
/// Band roots from two fast starts (state space, fit) refined on the same exact T (relative).
constexpr double kSameExactRoot = 1e-12;
/// A multiple root's null space: singular values of the scaled T(s) below this share of the
/// largest.
constexpr double kNullShare = 1e-9;

model::Vehicle load(const std::string& example) {
  return model::loadVehicle(lvstab::testing::sourcePath("examples/" + example));
}

class NetworkExampleTest : public ::testing::TestWithParam<std::string> {};

TEST_P(NetworkExampleTest, IsAGeneralNetwork) {
  const model::Vehicle v = load(GetParam());
  ASSERT_TRUE(v.propulsion.has_value());
  EXPECT_EQ(v.propulsion->singleSystem(), nullptr);
  EXPECT_GE(v.propulsion->description().systems.size(), 2U);
}

TEST_P(NetworkExampleTest, FrequencyDomainEqualsStateSpace) {
  const model::Vehicle v = load(GetParam());
  const propulsion::StateSpaceResult ss = propulsion::lumpedStateSpace(*v.propulsion);
  ASSERT_EQ(ss.status, propulsion::StateSpaceStatus::kOk) << ss.message;
  for (const Complex s :
       {Complex(0.0, kTwoPi * 3.0), Complex(0.0, kTwoPi * 17.5), Complex(0.0, kTwoPi * 55.0),
        Complex(-8.0, kTwoPi * 25.0), Complex(12.0, kTwoPi * 40.0)}) {
    const MatrixXcd r = v.propulsion->velocityImpedance(s);
    const MatrixXcd rs = ss.model.evaluate(s);
    ASSERT_EQ(r.rows(), rs.rows());
    ASSERT_EQ(r.cols(), rs.cols());
    EXPECT_LE((r - rs).cwiseAbs().maxCoeff(), kStateSpaceAgreement * r.cwiseAbs().maxCoeff())
        << "s = " << s;
  }
}

/// Identical branches on identical pump nodes: the modes of the branches against one another
/// are roots of multiplicity (branches - 1) (the patterns summing to zero, one irreducible
/// representation of the permutations of the branches). The exact method lists a root of
/// multiplicity m m times (its multiplicity certified by the null space of T(z), or the winding of
/// det T around it); the reference is the symmetry, and the null space of T(s) (geometric
/// multiplicity, by SVD).
class NetworkMultipleRootTest : public ::testing::TestWithParam<std::pair<std::string, int>> {};

TEST_P(NetworkMultipleRootTest, MultiplicityIsTheSymmetrysAndTheNullSpaces) {
  const model::Vehicle v = load(GetParam().first);
  const int expected = GetParam().second;
  Overrides exact;
  exact.method = Method::kExact;
  const PogoResult r = analyze(v, exact).result;
  ASSERT_EQ(r.status, PogoStatus::kOk) << r.fullReport();
  const CoupledProblem problem = coupledProblem(v);
  const double omega_ref = r.options.band.omegaMax();
  int multiple = 0;
  for (std::size_t i = 0; i < r.roots.size();) {
    std::size_t j = i;
    while (j < r.roots.size() && r.roots[j].s == r.roots[i].s) ++j;
    const int m = static_cast<int>(j - i);
    if (r.roots[i].kind == RootKind::kBand && m > 1) {
      ++multiple;
      EXPECT_EQ(m, expected) << r.roots[i].s;
      MatrixXcd t;
      problem.assembleScaled(r.roots[i].s, omega_ref, t);
      const Eigen::JacobiSVD<MatrixXcd> svd(t);
      const Eigen::VectorXd& sv = svd.singularValues();
      const Eigen::Index n = sv.size();
      for (Eigen::Index k = n - m; k < n; ++k)
        EXPECT_LE(sv(k), kNullShare * sv(0)) << r.roots[i].s << " sigma " << k;
      EXPECT_GT(sv(n - m - 1), kNullShare * sv(0)) << r.roots[i].s;
    }
    i = j;
  }
  EXPECT_GE(multiple, 3);
}

/// The fast method's effective mass M_ss = M - L_sp M_pq L_qs (the whole augmented mass is
/// [[M_ss, M_sa], [0, I]]: nonsingular exactly when M_ss is): on the booster example its
/// reciprocal condition, from the network's own added mass, is far from singular, and the
/// fast method must not report it singular (it did: the augmented mass's condition includes
/// the coupling block M_sa, residues over Im p against the augmentation's identity block).
TEST(NetworkExamples, BoostersEffectiveMassIsNotSingular) {
  const model::Vehicle v = load("core_two_boosters.yaml");
  const CoupledProblem problem = coupledProblem(v);
  const MatrixXd m_pq = propulsion::asymptoticAddedMass(*v.propulsion);
  const Eigen::Index n = problem.size();
  const MatrixXd m_ss = problem.mass() - problem.dofs().forceSelection(n) * m_pq *
                                             problem.dofs().velocitySelection(n);
  const VectorXd d = problem.dofScale();
  const MatrixXd scaled = d.asDiagonal() * m_ss * d.asDiagonal();
  constexpr double kFarFromSingular = 1e-3;  // the fast method refuses below 1e-13
  EXPECT_GT(Eigen::PartialPivLU<MatrixXd>(scaled).rcond(), kFarFromSingular);
  Overrides fast;
  fast.method = Method::kFast;
  const PogoResult r = analyze(v, fast).result;
  ASSERT_TRUE(r.fast.has_value());
  EXPECT_NE(r.fast->status, FastStatus::kIllConditioned) << r.fast->message;
}

/// The pole-residue form of the state space (the fast method's R on a general lumped network)
/// equals the network's frequency-domain R(s), an independent route, on and off the axis,
/// next to the poles of the booster example's clusters too (83 and 324 rad/s).
TEST_P(NetworkExampleTest, StateSpaceFitIsR) {
  const model::Vehicle v = load(GetParam());
  const PogoOptions options = resolveOptions(v);
  const StateSpaceFitResult ss =
      stateSpaceFit(*v.propulsion, options.band, options.fast.rank_tolerance);
  ASSERT_TRUE(ss.fit) << ss.message;
  EXPECT_LE(ss.fit->error, kStateSpaceFitAgreement);
  EXPECT_EQ(ss.fit->fit.poles.size(), ss.fit->states);
  for (const Complex s :
       {Complex(0.0, kTwoPi * 2.3), Complex(0.0, kTwoPi * 71.0), Complex(-26.5, 83.0),
        Complex(-203.0, 323.5), Complex(-150.0, kTwoPi * 20.0), Complex(15.0, kTwoPi * 45.0)}) {
    const MatrixXcd r = v.propulsion->velocityImpedance(s);
    const MatrixXcd rf = ss.fit->fit.evaluate(s);
    EXPECT_LE((rf - r).norm(), kStateSpaceFitVsR * r.norm()) << "s = " << s;
  }
}

/// The check of the form: a form that is not R (one residue of the engine-out example's form
/// off by a share far above the agreement) is refused, naming the difference; the form itself
/// passes the same check.
TEST(NetworkExamples, StateSpaceFitThatIsNotRIsRefused) {
  const model::Vehicle v = load("stage1_lox_kerosene_engine_out.yaml");
  const PogoOptions options = resolveOptions(v);
  const StateSpaceFitResult good =
      stateSpaceFit(*v.propulsion, options.band, options.fast.rank_tolerance);
  ASSERT_TRUE(good.fit) << good.message;
  const StateSpaceFitResult again =
      detail::checkedStateSpaceFit(*v.propulsion, options.band, good.fit->fit, good.fit->states);
  ASSERT_TRUE(again.fit) << again.message;
  EXPECT_EQ(again.fit->error, good.fit->error);
  // The pole with the largest residue (the first of a pair: its conjugate follows) and its
  // conjugate: residues off by 1e-3.
  ImpedanceFit wrong = good.fit->fit;
  std::size_t largest = 0;
  for (std::size_t k = 0; k < wrong.residues.size(); ++k)
    if (wrong.residues[k].norm() > wrong.residues[largest].norm()) largest = k;
  constexpr double kResidueError = 1e-3;
  wrong.residues[largest] *= 1.0 + kResidueError;
  if (wrong.poles(static_cast<Eigen::Index>(largest)).imag() > 0.0)
    wrong.residues[largest + 1] *= 1.0 + kResidueError;
  const StateSpaceFitResult refused =
      detail::checkedStateSpaceFit(*v.propulsion, options.band, wrong, good.fit->states);
  EXPECT_FALSE(refused.fit);
  EXPECT_NE(refused.message.find("differs from R(s)"), std::string::npos) << refused.message;
}

/// The exact method's P (poles of R refined on the exact R, orders from the ranks of their
/// residues) is the number of eigenvalues of the network's state matrix inside the region
/// (propulsionModes: one per conjugate pair, each copy of a multiple pole listed).
TEST(NetworkExamples, BoostersPoleCountIsTheStateSpacesAndComplete) {
  const model::Vehicle v = load("core_two_boosters.yaml");
  PogoOptions options = resolveOptions(v);
  options.method = Method::kExact;
  options.margins = MarginScope::kNone;
  options.name_roots = false;  // the continuation is not what this checks (6 s)
  EXPECT_EQ(useStateSpaceFit(*v.propulsion, options), "");
  const PogoResult r = analyze(coupledProblem(v), options);
  ASSERT_TRUE(r.fast && r.exact);
  EXPECT_TRUE(r.fast->from_state_space);
  const Completeness& c = r.exact->completeness;
  EXPECT_EQ(c.status, CompletenessStatus::kComplete) << c.message;
  const propulsion::ModesSummary modes = propulsion::propulsionModes(*v.propulsion);
  ASSERT_EQ(modes.status, propulsion::ModesStatus::kOk) << modes.message;
  const auto inside = [&](Complex z) {
    return z.real() > c.region_re_min && z.real() < c.region_re_max && z.imag() > c.region_im_min &&
           z.imag() < c.region_im_max;
  };
  const auto in_region =
      std::count_if(modes.modes.begin(), modes.modes.end(),
                    [&](const propulsion::PropulsionMode& m) { return inside(m.eigenvalue); });
  EXPECT_EQ(c.poles_inside, static_cast<int>(in_region));
  EXPECT_EQ(c.count, r.bandRootCount());
}

/// On the four-engine example the fit (the fast method before the state space) and the state
/// space start Newton from different eigenvalues; refined on the same exact T the band roots
/// agree, and both counts are complete.
TEST(NetworkExamples, StateSpaceAndFitGiveTheSameExactRoots) {
  const model::Vehicle v = load("stage1_lox_kerosene_engine_out.yaml");
  const CoupledProblem problem = coupledProblem(v);
  PogoOptions options = resolveOptions(v);
  options.margins = MarginScope::kNone;
  options.name_roots = false;
  const PogoResult fitted = analyze(problem, options);
  EXPECT_EQ(useStateSpaceFit(*v.propulsion, options), "");
  ASSERT_TRUE(options.fast.state_space);
  const PogoResult realized = analyze(problem, options);
  ASSERT_TRUE(fitted.fast && realized.fast);
  EXPECT_FALSE(fitted.fast->from_state_space);
  EXPECT_TRUE(realized.fast->from_state_space);
  EXPECT_EQ(fitted.exact->completeness.status, CompletenessStatus::kComplete);
  EXPECT_EQ(realized.exact->completeness.status, CompletenessStatus::kComplete);
  std::vector<Complex> a;
  std::vector<Complex> b;
  for (const Root& x : fitted.roots)
    if (x.kind == RootKind::kBand) a.push_back(x.s);
  for (const Root& x : realized.roots)
    if (x.kind == RootKind::kBand) b.push_back(x.s);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i)
    EXPECT_LE(std::abs(a[i] - b[i]), kSameExactRoot * std::abs(a[i])) << a[i] << " " << b[i];
  EXPECT_LE(realized.max_fast_vs_exact, fitted.max_fast_vs_exact);
}

/// Where the state space is not used: the single-system shorthand (seed 000's fit), an
/// explicit fit order (asks for the fit; solveFast fits even when a state space is given), a
/// network that is not lumped.
TEST(NetworkExamples, StateSpaceFitOnlyForGeneralLumpedNetworksWithAutomaticOrder) {
  const model::Vehicle one = load("stage1_60s.yaml");
  PogoOptions options = resolveOptions(one);
  EXPECT_NE(useStateSpaceFit(*one.propulsion, options), "");
  EXPECT_FALSE(options.fast.state_space);

  const model::Vehicle distributed = load("stage1_60s_distributed.yaml");
  const StateSpaceFitResult none =
      stateSpaceFit(*distributed.propulsion, options.band, options.fast.rank_tolerance);
  EXPECT_FALSE(none.fit);
  EXPECT_NE(none.message.find("not lumped"), std::string::npos) << none.message;

  const model::Vehicle v = load("stage1_lox_kerosene_engine_out.yaml");
  Overrides order;
  constexpr int kExplicitOrder = 30;
  order.fit_order = kExplicitOrder;
  PogoOptions explicit_order = resolveOptions(v, order);
  EXPECT_NE(useStateSpaceFit(*v.propulsion, explicit_order), "");
  EXPECT_FALSE(explicit_order.fast.state_space);
  PogoOptions automatic = resolveOptions(v);
  EXPECT_EQ(useStateSpaceFit(*v.propulsion, automatic), "");
  ASSERT_TRUE(automatic.fast.state_space);
  automatic.fast.fit_order = kExplicitOrder;
  const FastResult fitted = solveFast(coupledProblem(v), automatic.band, automatic.fast);
  EXPECT_FALSE(fitted.from_state_space);
  EXPECT_EQ(fitted.fit_order, kExplicitOrder);
}

INSTANTIATE_TEST_SUITE_P(Examples, NetworkMultipleRootTest,
                         ::testing::Values(std::make_pair("stage1_lox_kerosene.yaml", 3),
                                           std::make_pair("stage1_lox_kerosene_engine_out.yaml",
                                                          2)));

INSTANTIATE_TEST_SUITE_P(Examples, NetworkExampleTest,
                         ::testing::Values("stage1_lox_kerosene.yaml",
                                           "stage1_lox_kerosene_engine_out.yaml",
                                           "core_two_boosters.yaml"));

}  // namespace
}  // namespace lvstab::pogo
