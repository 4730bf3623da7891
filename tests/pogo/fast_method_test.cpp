// lvstab pogo — fast method against closed-form characteristic polynomials.
#include "lvstab/pogo/fast_method.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "lvstab/core/numeric.h"
#include "test_problems.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

using lvstab::testing::relativelyNear;
using testing::OneModeLine;

constexpr double kRootTolerance = 1e-9;  // eigenvalues of a rational R: round-off level

Complex nearest(const std::vector<Complex>& set, Complex z) {
  return *std::min_element(set.begin(), set.end(),
                           [z](Complex a, Complex b) { return std::abs(a - z) < std::abs(b - z); });
}

TEST(FastMethod, OneDofAgainstOneModeLineMatchesCharacteristicPolynomial) {
  const OneModeLine line;
  const CoupledProblem problem = line.problem();
  Band band;
  band.fmin_hz = 1.0;
  band.fmax_hz = 30.0;
  const FastResult fast = solveFast(problem, band, FastOptions{});
  ASSERT_EQ(fast.status, FastStatus::kOk) << fast.briefReport();
  const std::vector<Complex> exact = line.exactRoots();
  ASSERT_EQ(fast.eigenvalues.size(), exact.size()) << fast.briefReport();
  for (const Complex& z : exact) {
    EXPECT_TRUE(relativelyNear(nearest(fast.eigenvalues, z), z, kRootTolerance));
  }
}

}  // namespace
}  // namespace lvstab::pogo
