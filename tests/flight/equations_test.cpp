// Closed forms and limiting cases of the frozen-time equations (DESIGN.md section 2).
#include <algorithm>
#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "flight/equations_internal.h"
#include "flight_test_support.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

using testing::directResponse;
using testing::readText;
using testing::rigidVehicle;
using cd = std::complex<double>;

constexpr double kTight = 1e-9;

std::vector<cd> eigenvalues(const Eigen::MatrixXd& A) {
  const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
  std::vector<cd> v(es.eigenvalues().data(), es.eigenvalues().data() + es.eigenvalues().size());
  return v;
}

// Rigid vehicle, no aerodynamics: theta/delta = mu_c / s^2.
TEST(FlightEquations, RigidVehicleWithoutAeroIsMuCOverSSquared) {
  const FrozenPlane p = evaluate(readText(rigidVehicle("")).planes[0], 0.0);
  const double mu_c = 1.5e6 * 20.0 / 4.0e6;
  const SecondOrderEquations eq = buildEquations(p);
  const StateSpace air = airframeStateSpace(eq);
  for (double w : {0.1, 1.0, 7.0, 50.0}) {
    const cd s(0.0, w);
    // Route 1: state space theta = e_theta (sI - A)^{-1} B_delta.
    Eigen::MatrixXcd M = -air.A.cast<cd>();
    M.diagonal().array() += s;
    const Eigen::VectorXcd x = M.partialPivLu().solve(air.B.col(0).cast<cd>());
    EXPECT_TRUE(lvstab::testing::relativelyNear(x(1), mu_c / (s * s), kTight)) << "w = " << w;
    // Route 2: the second-order equations solved directly.
    EXPECT_TRUE(lvstab::testing::relativelyNear(directResponse(eq, s)(1), mu_c / (s * s), kTight));
  }
}

// Aerodynamics only (zdot/V negligible): theta poles at +/- sqrt(mu_alpha).
TEST(FlightEquations, AeroOnlyPolesArePlusMinusSqrtMuAlpha) {
  const FrozenPlane p = evaluate(
      readText("allow_implausible: true  # the limit V -> infinity\n" +
               rigidVehicle(
                   "", "{velocity: 1.0e9, normal_force_slope: 5.0e5, center_of_pressure: 28.0}"))
          .planes[0],
      0.0);
  const double mu_alpha = 5.0e5 * 8.0 / 4.0e6;
  EXPECT_NEAR(p.muAlpha(), mu_alpha, kTight);
  const std::vector<cd> ev = eigenvalues(airframeStateSpace(buildEquations(p)).A);
  const double r = std::sqrt(mu_alpha);
  int found = 0;
  for (const cd& s : ev) {
    if (std::abs(s - cd(r, 0)) < 1e-6 * r || std::abs(s - cd(-r, 0)) < 1e-6 * r) ++found;
  }
  EXPECT_EQ(found, 2);
}

// Pendulum slosh: omega^2 = a_x / L; the coupled pole tends to it for a tiny slosh mass.
TEST(FlightEquations, PendulumSloshFrequency) {
  const double a_x = 1.5e6 / 1.0e5;  // F/m, no drag
  const double L = 0.8;
  const FrozenPlane p = evaluate(
      readText(rigidVehicle("  slosh: [{name: s, mass: 0.01, station: 30.0, pendulum_length: 0.8,"
                            " damping: 0.0}]\n"))
          .planes[0],
      0.0);
  ASSERT_EQ(p.slosh.size(), 1u);
  EXPECT_NEAR(p.slosh[0].omega_rad_s, std::sqrt(a_x / L), kTight);
  const std::vector<cd> ev = eigenvalues(airframeStateSpace(buildEquations(p)).A);
  double best = 1e9;
  for (const cd& s : ev) best = std::min(best, std::abs(std::abs(s.imag()) - std::sqrt(a_x / L)));
  EXPECT_LT(best, 1e-6 * std::sqrt(a_x / L));  // mass ratio 1e-7
  // Tank formula (SP-106), evaluated independently here.
  const double R = 2.0, h = 3.0;
  EXPECT_NEAR(cylindricalTankSloshOmega(a_x, R, h),
              std::sqrt(1.841 * a_x / R * std::tanh(1.841 * h / R)), kTight);
}

// A rigid rotation used as a pseudo-mode (phi = -x, sigma = -1, omega = 0, M = I) reproduces
// the rotation equation, and a rigid tilt produces no thrust-follower moment.
TEST(FlightEquations, RigidRotationPseudoModeReproducesTheRotationEquation) {
  FrozenPlane p = evaluate(
      readText(rigidVehicle(
                   "  slosh: [{name: s, mass: 3000.0, station: 30.0, omega: 3.0, damping: 0.01}]\n",
                   "{velocity: 400.0, normal_force_slope: 5.0e5, center_of_pressure: 28.0}",
                   "{mass: 800.0, cg_from_gimbal: 0.5, inertia_about_gimbal: 900.0}"))
          .planes[0],
      0.0);
  // The pseudo-mode is not orthogonal to the dry rigid body (its phi = -x about the wet CG), so
  // it stands for a bending mode only without the slosh masses' share of the bending motion.
  p.slosh_bending_coupling = false;
  FrozenMode pseudo;
  pseudo.name = "rotation";
  pseudo.omega_rad_s = 0.0;
  pseudo.damping = 0.0;
  pseudo.generalized_mass_kg = p.inertia_kg_m2;
  auto phiAt = [](double x) { return -x; };
  pseudo.phi_gimbal = phiAt(-p.l_c_m);
  pseudo.sigma_gimbal = -1.0;
  pseudo.phi_cp = phiAt(p.x_cp_m);
  pseudo.sigma_cp = -1.0;
  pseudo.phi_slosh = {phiAt(p.slosh[0].x_m)};
  pseudo.sigma_slosh = {-1.0};
  p.bending.push_back(pseudo);
  const SecondOrderEquations eq = buildEquations(p);
  const int th = 1;
  const int q = 3;  // z, theta, slosh, pseudo-mode
  ASSERT_EQ(eq.size(), 4);
  Eigen::MatrixXd swapped = eq.mass;
  swapped.col(th).swap(swapped.col(q));
  EXPECT_TRUE(lvstab::testing::matricesNear(Eigen::MatrixXd(swapped.row(q)),
                                            Eigen::MatrixXd(eq.mass.row(th)), kTight,
                                            lvstab::testing::Tolerance::kRelative));
  EXPECT_TRUE(lvstab::testing::matricesNear(Eigen::MatrixXd(eq.stiffness.row(q)),
                                            Eigen::MatrixXd(eq.stiffness.row(th)), kTight,
                                            lvstab::testing::Tolerance::kRelative));
  EXPECT_TRUE(lvstab::testing::matricesNear(Eigen::MatrixXd(eq.damping.row(q)),
                                            Eigen::MatrixXd(eq.damping.row(th)), kTight,
                                            lvstab::testing::Tolerance::kRelative));
  EXPECT_NEAR(eq.b_delta(q), eq.b_delta(th), kTight * std::abs(eq.b_delta(th)));
  EXPECT_NEAR(eq.b_delta_ddot(q), eq.b_delta_ddot(th), kTight * std::abs(eq.b_delta_ddot(th)));
  EXPECT_NEAR(eq.b_wind(q), eq.b_wind(th), kTight * std::abs(eq.b_wind(th)));
  // No thrust-follower moment from a rigid tilt; its lateral thrust component is -F q, as the
  // -(F - D) theta of the rigid translation (no drag here).
  EXPECT_NEAR(eq.stiffness(th, q), 0.0, kTight * eq.stiffness.cwiseAbs().maxCoeff());
  const double F = 1.5e6;
  EXPECT_NEAR(eq.stiffness(0, q), F, kTight * F);
}

// Tail wags dog: theta/delta vanishes at omega^2 = (T_c l_c + m_E l_E a_x) / (I_E + m_E l_E l_c);
// the usual omega_TWD^2 = T_c l_c / (I_E + m_E l_E l_c) neglects m_E l_E a_x.
TEST(FlightEquations, TailWagsDogZero) {
  const double Tc = 1.5e6, lc = 20.0, mE = 800.0, lE = 0.5, IE = 900.0;
  const FrozenPlane p = evaluate(
      readText(
          rigidVehicle("", "", "{mass: 800.0, cg_from_gimbal: 0.5, inertia_about_gimbal: 900.0}"))
          .planes[0],
      0.0);
  const double w_twd = std::sqrt(Tc * lc / (IE + mE * lE * lc));
  const double a_x = Tc / 1.0e5;
  const double w_exact = std::sqrt((Tc * lc + mE * lE * a_x) / (IE + mE * lE * lc));
  ASSERT_TRUE(p.tailWagsDogOmega().has_value());
  EXPECT_NEAR(*p.tailWagsDogOmega(), w_twd, kTight * w_twd);
  ASSERT_TRUE(p.tailWagsDogOmegaExact().has_value());
  EXPECT_NEAR(*p.tailWagsDogOmegaExact(), w_exact, kTight * w_exact);
  EXPECT_NEAR(w_exact, w_twd, 1e-3 * w_twd);
  const SecondOrderEquations eq = buildEquations(p);
  const cd at_zero = directResponse(eq, cd(0.0, w_exact))(1);
  const cd nearby = directResponse(eq, cd(0.0, 0.5 * w_twd))(1);
  EXPECT_LT(std::abs(at_zero), 1e-9 * std::abs(nearby));
  // The loop sees the zero too: L(j omega_TWD) = 0 with attitude feedback only.
  const StateSpace loop = loopStateSpace(p, eq, 0);
  EXPECT_LT(std::abs(openLoopResponse(loop, 0.0, w_exact)),
            1e-9 * std::abs(openLoopResponse(loop, 0.0, 0.5 * w_twd)));
}

// Pade approximants against e^{-s tau} and their order of accuracy.
TEST(FlightEquations, PadeDelayApproximatesTheExponential) {
  const double tau = 0.02;
  for (int order : {1, 2, 4, 6}) {
    const StateSpace d = padeDelay(tau, order);
    for (double w : {1.0, 10.0, 50.0}) {
      const cd s(0.0, w);
      Eigen::MatrixXcd M = -d.A.cast<cd>();
      M.diagonal().array() += s;
      const cd value = d.D(0, 0) + (d.C.cast<cd>() * M.partialPivLu().solve(d.B.cast<cd>()))(0, 0);
      EXPECT_NEAR(std::abs(value), 1.0, 1e-12) << "all-pass, order " << order;
      // Error of the [N/N] approximant ~ (w tau)^(2N+1) / ((2N)! (2N+1)!)-ish: bound loosely.
      const double x = w * tau;
      const double bound = 2.0 * std::pow(x, 2 * order + 1) / std::tgamma(2 * order + 1.0);
      EXPECT_LT(std::abs(value - std::exp(-s * tau)), bound + 1e-13)
          << "order " << order << " w " << w;
    }
  }
}

}  // namespace
}  // namespace lvstab::flight
