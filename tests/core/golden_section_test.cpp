// lvstab core — golden-section search against closed-form minima.
#include "lvstab/core/golden_section.h"

#include <cmath>

#include <gtest/gtest.h>

namespace lvstab {
namespace {

constexpr double kWidth = 1e-10;  // bracket width at which the search stops
/// Near a smooth minimum f is flat: rounding of f (1e-16 relative) limits x to about
/// sqrt(1e-16) of the scale, whatever the bracket width.
constexpr double kFlatMinimum = 1e-7;

TEST(GoldenSection, FindsTheMinimumOfAParabola) {
  // (x - 1.3)^2 + 2 on [0, 3]: minimum 2 at 1.3.
  const auto f = [](double x) { return (x - 1.3) * (x - 1.3) + 2.0; };
  const GoldenSectionResult r =
      goldenSectionMinimum(f, 0.0, 3.0, 200, [](double a, double b) { return b - a < kWidth; });
  EXPECT_NEAR(r.x, 1.3, kFlatMinimum);
  EXPECT_NEAR(r.value, 2.0, 1e-15);
}

TEST(GoldenSection, FindsAMaximumAsTheMinimumOfTheNegative) {
  // cos on [-1, 2]: maximum 1 at 0.
  const GoldenSectionResult r =
      goldenSectionMinimum([](double x) { return -std::cos(x); }, -1.0, 2.0, 200,
                           [](double a, double b) { return b - a < kWidth; });
  EXPECT_NEAR(r.x, 0.0, kFlatMinimum);
  EXPECT_NEAR(-r.value, 1.0, 1e-12);
}

TEST(GoldenSection, StopsAtTheIterationCap) {
  // Each step costs one evaluation, plus the two interior points at the start.
  int calls = 0;
  const auto f = [&calls](double x) {
    ++calls;
    return x * x;
  };
  (void)goldenSectionMinimum(f, -1.0, 2.0, 7, [](double, double) { return false; });
  EXPECT_EQ(calls, 2 + 7);
}

}  // namespace
}  // namespace lvstab
