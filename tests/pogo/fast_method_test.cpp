// lvstab pogo — fast method against closed-form characteristic polynomials.
#include "lvstab/pogo/fast_method.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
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

TEST(FastMethod, FitFromACoarseGridHoldsOnAGridItNeverSaw) {
  // A transcendental R (a 0.1 s delay: 28 rad of phase over the fitted 0.5-45 Hz) with a
  // resonance of damping 0.01 at 25.3 Hz, between two samples of a 20-sample grid. The
  // fit (checked at the midpoints) is compared here with R on a 4001-sample grid.
  OneModeLine line;
  line.wp = kTwoPi * 25.3;
  line.zp = 0.01;
  const double b = line.b, z = line.zp, w = line.wp, mu = line.mu, tau = 0.1;
  const CoupledProblem problem(
      MatrixXd::Constant(1, 1, line.m), MatrixXd::Constant(1, 1, line.c),
      MatrixXd::Constant(1, 1, line.k), CouplingDofs{0, 0, 0}, [=](Complex s) {
        MatrixXcd r = MatrixXcd::Zero(4, 2);
        r(3, 0) = b * s * std::exp(-s * tau) / (s * s + 2.0 * z * w * s + w * w) + mu * s;
        return r;
      });
  Band band;
  band.fmin_hz = 1.0;
  band.fmax_hz = 30.0;
  FastOptions options;
  options.fit_samples = 20;
  options.fit_tolerance = 1e-6;
  const FastResult fast = solveFast(problem, band, options);
  ASSERT_EQ(fast.status, FastStatus::kOk) << fast.briefReport();
  EXPECT_EQ(fast.fit_samples, 1 + 19 * (1 << fast.fit_refits));
  double error2 = 0.0;
  double norm2 = 0.0;
  for (int k = 0; k <= 4000; ++k) {
    const Complex s(0.0, kTwoPi * (0.5 + 44.5 * k / 4000.0));
    const Complex exact = problem.impedance(s)(3, 0) / s;
    error2 += std::norm(fast.fit.evaluate(s)(3, 0) / s - exact);
    norm2 += std::norm(exact);
  }
  EXPECT_LE(std::sqrt(error2 / norm2), 10.0 * options.fit_tolerance);
}

TEST(FastMethod, SampleOptionsAreValidated) {
  FastOptions options;
  options.max_fit_samples = options.fit_samples - 1;
  try {
    options.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_fit_samples: expected an integer in [fit_samples"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lvstab::pogo
