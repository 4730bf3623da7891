// Sensitivities of the exact roots against central differences of the roots themselves
// (each model re-analysed with p (1 +- h)): a second, independent way to the same derivative.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <optional>
#include <regex>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/uncertainty/sensitivity.h"
#include "test_support.h"

namespace lvstab::uncertainty {
namespace {

constexpr double kRootStep = 1e-4;  ///< relative step of the root differences
constexpr std::array<double, 4> kMultiples = {-2.0, -1.0, 1.0, 2.0};
constexpr double kRelativeTolerance = 1e-5;  ///< of |p ds/dp|, floored below
/// Floor of the scale of p ds/dp: a root that hardly moves is compared with 1e-5 of this
/// share of its own |s| (the difference of roots converged to ~1e-12 |s| cannot do better).
constexpr double kScaleFloorShareOfS = 1e-3;

std::vector<Complex> bandRoots(const model::Vehicle& v) {
  std::vector<Complex> out;
  for (const pogo::Root& r : pogo::analyze(v).result.roots) {
    if (r.kind == pogo::RootKind::kBand) out.push_back(r.s);
  }
  return out;
}

Complex nearest(const std::vector<Complex>& roots, Complex s) {
  Complex best = roots.front();
  for (Complex r : roots) {
    if (std::abs(r - s) < std::abs(best - s)) best = r;
  }
  return best;
}

/// The first parameter whose path matches.
std::optional<std::string> findPath(const ModelDocument& doc, const std::string& pattern) {
  const std::regex re(pattern);
  for (const Parameter& p : doc.parameters()) {
    if (std::regex_match(p.path, re)) return p.path;
  }
  return std::nullopt;
}

class SensitivityOnExample : public ::testing::TestWithParam<std::string> {};

TEST_P(SensitivityOnExample, MatchesCentralDifferencesOfTheExactRoots) {
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/" + GetParam()));
  std::vector<std::string> paths;
  for (const char* pattern :
       {R"(propulsion\.feedline\[\d+\]\.compliance)",
        R"(propulsion\.feedline\[\d+\]\.cavitation_compliance)",
        R"(propulsion\.feedline\[\d+\]\.gain)", R"(propulsion\.feedline\[\d+\]\.length)",
        R"(structure\.nodes\[5\]\.mass)", R"(structure\.damping\.modal)"}) {
    if (const std::optional<std::string> p = findPath(doc, pattern)) paths.push_back(*p);
  }
  ASSERT_GE(paths.size(), 5U);
  const SensitivityResult result = sensitivities(doc, paths);
  ASSERT_FALSE(result.roots.empty());
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const double p0 = doc.value(paths[k]);
    const double h = kRootStep * p0;
    std::array<std::vector<Complex>, 4> roots;  // at p0 - 2h, p0 - h, p0 + h, p0 + 2h
    for (std::size_t j = 0; j < roots.size(); ++j) {
      roots[j] = bandRoots(doc.vehicleWith({{paths[k], p0 + kMultiples[j] * h}}));
    }
    for (const RootSensitivities& rs : result.roots) {
      const Complex s = rs.root.s;
      // Fourth-order central difference of the roots themselves.
      const Complex reference = (nearest(roots[0], s) - 8.0 * nearest(roots[1], s) +
                                 8.0 * nearest(roots[2], s) - nearest(roots[3], s)) /
                                (12.0 * h);
      const ParameterSensitivity& ps = rs.parameters[k];
      ASSERT_TRUE(ps.ok) << ps.message;
      const double scale = std::max(std::abs(p0 * reference), kScaleFloorShareOfS * std::abs(s));
      EXPECT_LE(std::abs(p0 * (ps.ds_dp - reference)), kRelativeTolerance * scale)
          << GetParam() << " " << paths[k] << " root " << s << ": " << ps.ds_dp << " vs "
          << reference;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PogoExamples, SensitivityOnExample,
                         ::testing::Values("stage1_60s.yaml", "stage1_60s_distributed.yaml",
                                           "stage1_60s_unstable.yaml"));

TEST(Sensitivity, DampingRatioAndFrequencyFollowFromDsDp) {
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const SensitivityResult result = sensitivities(doc, {"structure.damping.modal"});
  for (const RootSensitivities& rs : result.roots) {
    const ParameterSensitivity& ps = rs.parameters.front();
    const Complex s = rs.root.s;
    // zeta(s + eps ds) - zeta(s), to first order, by finite difference in the s-plane.
    const double eps = 1e-7 * std::abs(s) / std::abs(ps.ds_dp);
    const Complex s2 = s + eps * ps.ds_dp;
    const double zeta_slope = (-s2.real() / std::abs(s2) - (-s.real() / std::abs(s))) / eps;
    EXPECT_NEAR(ps.dzeta_dp, zeta_slope, 1e-5 * std::abs(ps.dzeta_dp) + 1e-12);
    EXPECT_NEAR(ps.dfreq_dp, ps.ds_dp.imag() / (2.0 * std::acos(-1.0)), 1e-14);
    EXPECT_DOUBLE_EQ(ps.normalized, ps.value * ps.dzeta_dp);
  }
}

}  // namespace
}  // namespace lvstab::uncertainty
