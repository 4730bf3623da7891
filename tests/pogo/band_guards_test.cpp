// lvstab pogo — guards of issue 18: the counting region for any band, the band beyond the
// model, the direct method's missing proof and its cap, the contour's cap.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lvstab/core/numeric.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/exact_method.h"
#include "lvstab/structure/modal_analysis.h"
#include "lvstab/structure/structural_model.h"
#include "pogo/analysis_internal.h"
#include "pogo/exact_internal.h"
#include "test_problems.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kSameRoot = 1e-8;             // relative: one root found in two bands
constexpr double kDenseReach = 1e-10;          // relative: the dense reach against a closed form
constexpr double kPowerIterationReach = 1e-2;  // relative: the power iteration (a lower bound)

model::Vehicle defaultExample() {
  return model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
}

PogoResult analyzeDefault(double fmax_hz, Method method = Method::kExact) {
  Overrides o;
  o.fmax_hz = fmax_hz;
  o.method = method;
  return analyze(defaultExample(), o).result;
}

bool mentions(const std::vector<std::string>& warnings, const std::string& text) {
  for (const std::string& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

TEST(BandGuards, RegionStaysInTheUpperHalfPlaneForWideBands) {
  for (double fmax : {300.0, 1000.0, 10000.0}) {
    const PogoResult r = analyzeDefault(fmax);
    ASSERT_TRUE(r.exact) << fmax;
    const Completeness& c = r.exact->completeness;
    // The lower edge stays within [pi fmin, 2 pi fmin] (moved by at most half of it).
    EXPECT_GE(c.region_im_min, 0.5 * r.options.band.omegaMin()) << fmax;
    EXPECT_LE(c.region_im_min, r.options.band.omegaMin()) << fmax;
    for (const Root& root : r.roots) {
      EXPECT_GE(root.s.imag(), 0.0) << fmax << ": " << root.s;
    }
  }
}

TEST(BandGuards, WiderBandIsCompleteAndKeepsTheNarrowBandsRoots) {
  // The 1-60 Hz roots are the same whatever band is asked for: every one of them is among
  // the 1-300 Hz roots, and the 1-300 Hz count is complete.
  const PogoResult narrow = analyzeDefault(60.0);
  const PogoResult wide = analyzeDefault(300.0);
  ASSERT_EQ(narrow.status, PogoStatus::kOk) << narrow.fullReport();
  EXPECT_EQ(wide.exact->completeness.status, CompletenessStatus::kComplete) << wide.fullReport();
  EXPECT_EQ(wide.exact->completeness.count, wide.exact->completeness.found);
  for (const Root& n : narrow.roots) {
    if (n.kind != RootKind::kBand) continue;
    bool found = false;
    for (const Root& w : wide.roots)
      found = found || std::abs(w.s - n.s) <= kSameRoot * std::abs(n.s);
    EXPECT_TRUE(found) << n.s;
  }
}

TEST(BandGuards, HighestStructuralFrequencyOfATwoMassChain) {
  // Free-free m1 - k - m2: omega^2 = k (1/m1 + 1/m2).
  const testing::OneModeLine line;
  MatrixXd m = MatrixXd::Zero(2, 2);
  m.diagonal() << 3000.0, 500.0;
  const double k = 2.0e8;
  MatrixXd kk(2, 2);
  kk << k, -k, -k, k;
  const CoupledProblem problem(m, MatrixXd::Zero(2, 2), kk, CouplingDofs{0, 0, 1},
                               line.impedance());
  const double expected = hzFromRadPerSecond(std::sqrt(k * (1.0 / 3000.0 + 1.0 / 500.0)));
  EXPECT_NEAR(highestStructuralFrequencyHz(problem), expected, kDenseReach * expected);
}

TEST(BandGuards, HighestStructuralFrequencyOfALongChainByPowerIteration) {
  // A uniform free-free chain of n masses: lambda_j = 4 k/m sin^2(j pi / (2 n)), j < n. Above
  // 600 DOFs the reach is a power iteration: a lower bound within about 1 %.
  const Eigen::Index n = 700;
  const double mass = 100.0;
  const double k = 1.0e7;
  MatrixXd m = mass * MatrixXd::Identity(n, n);
  MatrixXd kk = MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i + 1 < n; ++i) {
    kk(i, i) += k;
    kk(i + 1, i + 1) += k;
    kk(i, i + 1) -= k;
    kk(i + 1, i) -= k;
  }
  const testing::OneModeLine line;
  const CoupledProblem problem(m, MatrixXd::Zero(n, n), kk, CouplingDofs{0, 0, 1},
                               line.impedance());
  const double top = std::numbers::pi * static_cast<double>(n - 1) / (2.0 * static_cast<double>(n));
  const double expected = hzFromRadPerSecond(2.0 * std::sqrt(k / mass) * std::sin(top));
  const double found = highestStructuralFrequencyHz(problem);
  EXPECT_LE(found, expected * (1.0 + kDenseReach));
  EXPECT_GE(found, expected * (1.0 - kPowerIterationReach));
}

TEST(BandGuards, ReachOfTheDefaultExampleIsItsHighestMode) {
  // Against the structure module's own modal analysis (dense generalized eigensolver).
  const model::Vehicle v = defaultExample();
  const structure::ModalResult modes = structure::computeModes(*v.structure);
  ASSERT_GT(modes.frequency_hz.size(), 0);
  const double highest = modes.frequency_hz.maxCoeff();
  const PogoResult r = analyzeDefault(60.0);
  EXPECT_NEAR(r.reach.structure_max_hz, highest, kDenseReach * 1e3 * highest);
  EXPECT_TRUE(std::isfinite(r.reach.feed_max_hz));  // a lumped feed system
  EXPECT_GT(r.reach.feed_max_hz, 60.0);
  EXPECT_TRUE(r.warnings.empty()) << r.fullReport();
}

TEST(BandGuards, BandBeyondTheModelIsIncompleteAndSaysSo) {
  const PogoResult r = analyzeDefault(1e5);
  EXPECT_NE(r.status, PogoStatus::kOk) << r.fullReport();
  EXPECT_TRUE(mentions(r.warnings, "exceeds what the model resolves")) << r.fullReport();
  EXPECT_TRUE(mentions(r.warnings, "highest structural frequency")) << r.fullReport();
  EXPECT_TRUE(mentions(r.warnings, "highest feed-system frequency")) << r.fullReport();
  EXPECT_NE(r.message.find("exceeds what the model resolves"), std::string::npos) << r.message;
}

TEST(BandGuards, BandAboveTheStructureWarnsEvenWithADistributedFeed) {
  // A distributed line has no highest mode, so the model's reach is unbounded; the band is
  // still above the structure's highest mode (258 Hz on the default vehicle's 10 DOFs) at
  // 300 Hz and at 1e5 Hz: each run warns, naming it. At 1e5 Hz the run is not usable either
  // (the fast method fails there) and its message names the reach.
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s_distributed.yaml"));
  Overrides o;
  o.fmax_hz = 60.0;
  const PogoResult inside = analyze(v, o).result;
  EXPECT_EQ(inside.status, PogoStatus::kOk) << inside.fullReport();
  EXPECT_TRUE(inside.warnings.empty()) << inside.fullReport();
  EXPECT_FALSE(std::isfinite(inside.reach.feed_max_hz));
  for (double fmax : {300.0, 1e5}) {
    o.fmax_hz = fmax;
    const PogoResult r = analyze(v, o).result;
    EXPECT_TRUE(mentions(r.warnings, "reaches above the structure's highest mode (258.2 Hz)"))
        << fmax << r.fullReport();
  }
  o.fmax_hz = 1e5;
  const PogoResult far = analyze(v, o).result;
  EXPECT_FALSE(far.outcome().isUsable()) << far.fullReport();
}

TEST(BandGuards, BandBetweenTheStructureAndTheFeedSystemWarns) {
  // The default vehicle: structure up to 258.2 Hz, its lumped feed system up to 1241 Hz. A
  // band to 300 Hz is inside the feed system's reach and above the structure's: a warning
  // (the count itself is complete, BandGuards.WiderBandIsComplete...).
  const PogoResult r = analyzeDefault(300.0);
  EXPECT_TRUE(mentions(r.warnings, "reaches above the structure's highest mode")) << r.fullReport();
  EXPECT_FALSE(mentions(r.warnings, "exceeds what the model resolves")) << r.fullReport();
}

TEST(BandGuards, DirectMethodAloneIsIncomplete) {
  const CoupledProblem problem = testing::threeMassProblem();
  PogoOptions options;
  options.method = Method::kDirect;
  options.band.fmax_hz = 60.0;
  const PogoResult r = analyze(problem, options);
  EXPECT_EQ(r.status, PogoStatus::kIncomplete);
  EXPECT_NE(r.message.find("cannot prove completeness"), std::string::npos) << r.message;
  options.method = Method::kExact;
  const PogoResult exact = analyze(problem, options);
  EXPECT_EQ(exact.status, PogoStatus::kOk) << exact.fullReport();
}

TEST(BandGuards, DirectStartsAreCappedAndReported) {
  const CoupledProblem problem = testing::threeMassProblem();
  PogoOptions options;
  options.method = Method::kDirect;
  options.band.fmax_hz = 1000.0;
  options.direct.max_starts = 40;
  const PogoResult r = analyze(problem, options);
  ASSERT_TRUE(r.direct);
  EXPECT_TRUE(r.direct->capped);
  EXPECT_LE(r.direct->starts, options.direct.max_starts);
  // (1000 - 1) / 0.5 = 1998 columns, + 1, times two damping ratios.
  EXPECT_EQ(r.direct->requested_starts, 2 * 1999);
  EXPECT_TRUE(mentions(r.warnings, "capped at 40")) << r.fullReport();
  EXPECT_EQ(r.status, PogoStatus::kIncomplete);
}

/// The chain with a dashpot on the pump DOF (non-proportional damping: det T by LU, its phase
/// tracked whole; by modes the coupling factor alone turns so little that the contour needs
/// no more than its initial points).
TEST(BandGuards, ContourCapIsReported) {
  const CoupledProblem base = testing::threeMassProblem();
  MatrixXd c = base.damping();
  constexpr double kDashpotNsPerM = 5.0e3;
  c(1, 1) += kDashpotNsPerM;
  const CoupledProblem problem(base.mass(), c, base.stiffness(), base.dofs(),
                               [base](Complex s) { return base.impedance(s); });
  const double w = kTwoPi * 60.0;
  constexpr int kCap = 40;  // above the 4 x 9 initial points, below what the contour needs
  const Winding free = windingNumber(problem, -w, w, kTwoPi, w, w, 8, 1000000);
  ASSERT_TRUE(free.ok);
  ASSERT_GT(free.evaluations, kCap);
  EXPECT_FALSE(free.cap_hit);
  const Winding capped = windingNumber(problem, -w, w, kTwoPi, w, w, 8, kCap);
  EXPECT_FALSE(capped.ok);
  EXPECT_TRUE(capped.cap_hit);
  EXPECT_LE(capped.evaluations, kCap);
}

TEST(BandGuards, CapsAreValidated) {
  RefineOptions refine;
  refine.max_search_starts = 0;
  EXPECT_THROW(refine.validate(), InputError);
  refine = {};
  refine.max_contour_evaluations = 10;
  EXPECT_THROW(refine.validate(), InputError);
  DirectOptions direct;
  direct.max_starts = 0;
  EXPECT_THROW(direct.validate(), InputError);
}

}  // namespace
}  // namespace lvstab::pogo
