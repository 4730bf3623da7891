// lvstab pogo — log det T^(s) by modes (Sylvester's identity on the classically damped
// structure) against the LU of T^(s): two independent routes to one determinant.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/vehicle.h"
#include "pogo/determinant_internal.h"
#include "test_problems.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kSameLogAbs = 1e-9;  // |log|det| difference|, e-folds (det spans ~100 e-folds)
constexpr double kSameArg = 1e-9;     // rad, after wrapping to (-pi, pi]
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrapped(double a) { return std::remainder(a, kTwoPi); }

/// Points on and off the axis, next to the band's roots and poles and far from them.
std::vector<Complex> probePoints(double omega_ref) {
  std::vector<Complex> out;
  for (const double re : {-0.9, -0.3, -0.02, 0.0, 0.05, 0.7})
    for (const double im : {0.017, 0.1, 0.33, 0.61, 0.98})
      out.emplace_back(re * omega_ref, im * omega_ref);
  return out;
}

void expectSameDeterminant(const CoupledProblem& problem, double omega_ref) {
  const detail::LogDeterminant det(problem, omega_ref);
  ASSERT_TRUE(det.modal());
  for (const Complex& s : probePoints(omega_ref)) {
    const detail::LogDet a = det(s);
    const detail::LogDet b = det.byLu(s);
    ASSERT_TRUE(a.ok && b.ok) << s;
    EXPECT_NEAR(a.log_abs, b.log_abs, kSameLogAbs) << s;
    EXPECT_NEAR(wrapped(a.arg - b.arg), 0.0, kSameArg) << s;
  }
}

TEST(LogDeterminant, ModesEqualLuOnTheDefaultVehicle) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  expectSameDeterminant(coupledProblem(v), 2.0 * std::numbers::pi * 60.0);
}

TEST(LogDeterminant, ModesEqualLuOnTheTwoPropellantStage) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_lox_kerosene.yaml"));
  expectSameDeterminant(coupledProblem(v), 2.0 * std::numbers::pi * 60.0);
}

TEST(LogDeterminant, RayleighDampedChainIsModal) {
  expectSameDeterminant(testing::threeMassProblem(), 2.0 * std::numbers::pi * 40.0);
}

/// Non-proportional damping (a dashpot on one DOF of the chain): no modal route; the LU
/// gives the value.
TEST(LogDeterminant, NonProportionalDampingFallsBackToLu) {
  const CoupledProblem base = testing::threeMassProblem();
  MatrixXd c = base.damping();
  c(1, 1) += 5.0e3;
  const CoupledProblem problem(base.mass(), c, base.stiffness(), base.dofs(),
                               [base](Complex s) { return base.impedance(s); });
  const double omega_ref = 2.0 * std::numbers::pi * 40.0;
  const detail::LogDeterminant det(problem, omega_ref);
  EXPECT_FALSE(det.modal());
  const Complex s(-3.0, 120.0);
  EXPECT_EQ(det(s).log_abs, det.byLu(s).log_abs);
}

}  // namespace
}  // namespace lvstab::pogo
