// lvstab pogo — the shipped examples: fast vs exact, exact residuals, completeness, verdicts.
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "lvstab/core/numeric.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kFastVsExact = 1e-2;         // the criterion (paper: 1.13 %)
constexpr double kNetworkFastVsExact = 1e-6;  // issue 11, on the propulsion-network examples
constexpr double kResidual = 1e-10;           // exact roots: backward error
constexpr double kFurtherChange = 1e-10;      // or change under one more Newton step

model::Vehicle load(const std::string& example) {
  return model::loadVehicle(lvstab::testing::sourcePath("examples/" + example));
}

struct ExampleCase {
  std::string file;
  double fast_vs_exact;
};

void PrintTo(const ExampleCase& c, std::ostream* os) { *os << c.file; }

class ExampleTest : public ::testing::TestWithParam<ExampleCase> {};

TEST_P(ExampleTest, FastAgreesWithExactAndExactIsComplete) {
  const model::Vehicle v = load(GetParam().file);
  Overrides exact;
  exact.method = Method::kExact;
  const PogoResult r = analyze(v, exact).result;
  ASSERT_EQ(r.status, PogoStatus::kOk) << r.fullReport();
  EXPECT_EQ(r.exact->completeness.status, CompletenessStatus::kComplete) << r.fullReport();
  EXPECT_EQ(r.exact->completeness.count, r.bandRootCount());
  EXPECT_GE(r.bandRootCount(), 4);
  EXPECT_LE(r.max_fast_vs_exact, GetParam().fast_vs_exact) << r.fullReport();
  for (const Root& root : r.roots) {
    if (root.kind != RootKind::kBand) continue;
    EXPECT_TRUE(root.residual <= kResidual || root.further_change <= kFurtherChange)
        << root.s << " residual " << root.residual << " change " << root.further_change;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Examples, ExampleTest,
    ::testing::Values(ExampleCase{"stage1_60s.yaml", kFastVsExact},
                      ExampleCase{"stage1_60s_distributed.yaml", kFastVsExact},
                      ExampleCase{"stage1_60s_unstable.yaml", kFastVsExact},
                      ExampleCase{"stage1_lox_kerosene.yaml", kNetworkFastVsExact},
                      ExampleCase{"stage1_lox_kerosene_engine_out.yaml", kNetworkFastVsExact},
                      ExampleCase{"core_two_boosters.yaml", kNetworkFastVsExact}),
    [](const ::testing::TestParamInfo<ExampleCase>& param) {
      return param.param.file.substr(0, param.param.file.find('.'));
    });

TEST(Examples, CoarseGridIsDoubledUntilTheFitMeetsItsTolerance) {
  // 20 samples allow at most order 18 (fit::minimumSampleCount); the distributed line needs
  // more for 1e-8, so the first grid fails and is doubled (20 -> 39 -> ...). The final fit is
  // compared with the exact R(s)/s on 2001 frequencies it never saw.
  const model::Vehicle v = load("stage1_60s_distributed.yaml");
  const CoupledProblem problem = coupledProblem(v);
  FastOptions options = v.pogo.options.fast;
  options.fit_samples = 20;
  // The fit itself is checked: with the default rank_tolerance (1e-9 of the largest term)
  // the truncated residues move the small tank-force / pump-velocity entries by ~4e-5 of
  // their size (the roots by 4e-9).
  options.rank_tolerance = 1e-15;
  const FastResult fast = solveFast(problem, v.pogo.options.band, options);
  ASSERT_EQ(fast.status, FastStatus::kOk) << fast.briefReport();
  EXPECT_GE(fast.fit_refits, 1);
  EXPECT_EQ(fast.fit_samples, 1 + 19 * (1 << fast.fit_refits));
  EXPECT_GT(fast.fit_order, 18);
  Eigen::Matrix<double, 8, 1> error2 = Eigen::Matrix<double, 8, 1>::Zero();
  Eigen::Matrix<double, 8, 1> norm2 = Eigen::Matrix<double, 8, 1>::Zero();
  for (int k = 0; k <= 2000; ++k) {
    const Complex s(0.0, kTwoPi * (0.5 + 89.5 * k / 2000.0));
    const MatrixXcd exact = problem.impedance(s);
    const MatrixXcd fitted = fast.fit.evaluate(s);
    for (Eigen::Index e = 0; e < 8; ++e) {
      const Complex exact_over_s = exact(e / 2, e % 2) / s;
      const Complex fitted_over_s = fitted(e / 2, e % 2) / s;
      error2(e) += std::norm(fitted_over_s - exact_over_s);
      norm2(e) += std::norm(exact_over_s);
    }
  }
  const double worst_entry = error2.cwiseQuotient(norm2).cwiseSqrt().maxCoeff();
  EXPECT_LE(worst_entry, 10.0 * options.fit_tolerance);
}

TEST(Examples, VerdictsOfTheShippedVehicles) {
  for (const auto& [file, stable] :
       std::vector<std::pair<std::string, bool>>{{"stage1_60s.yaml", true},
                                                 {"stage1_60s_distributed.yaml", true},
                                                 {"stage1_60s_unstable.yaml", false}}) {
    const PogoResult r = analyze(load(file)).result;
    EXPECT_EQ(r.stable, stable) << file << "\n" << r.fullReport();
  }
}

TEST(Examples, DirectMethodFindsRootsOfTheDefaultExample) {
  Overrides all;
  all.method = Method::kAll;
  const PogoResult r = analyze(load("stage1_60s.yaml"), all).result;
  ASSERT_FALSE(r.comparison.empty());
  // Whatever the direct method finds must be exact roots (it may miss some).
  EXPECT_EQ(r.direct_spurious, 0) << r.fullReport();
  EXPECT_LT(r.direct_missed, static_cast<int>(r.comparison.size())) << r.fullReport();
}

}  // namespace
}  // namespace lvstab::pogo
