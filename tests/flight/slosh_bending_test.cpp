// The slosh masses' share of the bending motion (slosh_bending_coupling, docs/flight.md
// "Slosh masses in the bending motion"): the mass matrix against a second assembly from the
// kinetic energy, symmetry, the limiting cases, and the bending frequency a tiny slosh mass
// moves, against first-order perturbation theory.
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "flight_test_support.h"
#include "test_support.h"

// GCC reports a potential null dereference inside Eigen for element writes to freshly
// allocated dynamic matrices (the known false positive equations.cpp silences too).
#pragma GCC diagnostic ignored "-Wnull-dereference"

namespace lvstab::flight {
namespace {

using testing::readText;
using testing::rigidVehicle;

/// Round-off of a mass matrix assembled two ways, relative to its largest entry.
constexpr double kAssembly = 1e-13;
/// The bending frequency against the first-order formula, relative to omega: the neglected
/// terms are O((m phi^2 / M)^2) = 1e-12 here, the shift itself 5e-7.
constexpr double kPerturbation = 1e-10;

constexpr double kBendingOmega = 20.0;  // rad/s
constexpr double kSloshOmega = 3.0;     // rad/s
constexpr double kGeneralizedMass = 1.0e4;

/// Two slosh masses and two bending modes with shapes at the tanks; no thrust follower
/// (phi = sigma = 0 at the gimbal), no aerodynamics, no damping.
std::string twoTankModel(double slosh_mass, double phi_a, const std::string& extra = "") {
  const std::string mode_a = fmt::format(
      "    - {{name: b1, omega: {}, damping: 0.0, generalized_mass: {},\n"
      "       at: {{gimbal: {{phi: 0.0, sigma: 0.0}}, attitude: {{sigma: 0.0}}, rate: {{sigma: "
      "0.0}},\n"
      "            a: {{phi: {}, sigma: 0.0}}, b: {{phi: -0.4, sigma: 0.0}}}}}}\n",
      kBendingOmega, kGeneralizedMass, phi_a);
  const std::string mode_b =
      "    - {name: b2, omega: 55.0, damping: 0.0, generalized_mass: 3.0e4,\n"
      "       at: {gimbal: {phi: 0.0, sigma: 0.0}, attitude: {sigma: 0.0}, rate: {sigma: 0.0},\n"
      "            a: {phi: 0.7, sigma: 0.0}, b: {phi: 1.3, sigma: 0.0}}}\n";
  return rigidVehicle(
      fmt::format("  slosh:\n"
                  "    - {{name: a, mass: {}, station: 30.0, omega: {}, damping: "
                  "0.0}}\n"
                  "    - {{name: b, mass: 2000.0, station: 8.0, omega: 4.5, "
                  "damping: 0.0}}\n"
                  "  bending:\n{}{}{}",
                  slosh_mass, kSloshOmega, mode_a, mode_b, extra));
}

/// The mass matrix from the kinetic energy: the rigid body [m, I] (which holds the slosh
/// masses), the dry modes' M_i, and each slosh mass j moving with z - x_j theta + sum phi_i
/// q_i + xi_j, minus its rigid part already in m and I.
Eigen::MatrixXd massFromKineticEnergy(const FrozenPlane& p, bool with_bending_share) {
  const int ns = static_cast<int>(p.slosh.size());
  const int nb = static_cast<int>(p.bending.size());
  const int n = 2 + ns + nb;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  M(0, 0) = p.mass_kg;
  M(1, 1) = p.inertia_kg_m2;
  for (int i = 0; i < nb; ++i) M(2 + ns + i, 2 + ns + i) = p.bending[i].generalized_mass_kg;
  for (int j = 0; j < ns; ++j) {
    const FrozenSlosh& s = p.slosh[static_cast<std::size_t>(j)];
    Eigen::VectorXd rigid = Eigen::VectorXd::Zero(n);
    rigid(0) = 1.0;
    rigid(1) = -s.x_m;
    Eigen::VectorXd bending = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < nb; ++i) {
      bending(2 + ns + i) = p.bending[i].phi_slosh[static_cast<std::size_t>(j)];
    }
    Eigen::VectorXd v = rigid + bending;
    v(2 + j) = 1.0;
    M += s.mass_kg * (v * v.transpose() - rigid * rigid.transpose());
    // Without the bending share only the xi_j row and column keep phi (the slosh equation and
    // its tank reaction): the rigid-bending and bending-bending products are dropped.
    if (!with_bending_share) {
      M -= s.mass_kg * (rigid * bending.transpose() + bending * rigid.transpose() +
                        bending * bending.transpose());
    }
  }
  return M;
}

TEST(SloshBending, MassMatrixIsTheKineticEnergysSecondAssemblyAndSymmetric) {
  for (const bool on : {true, false}) {
    const std::string extra = on ? "" : "  slosh_bending_coupling: false\n";
    const FrozenPlane p = evaluate(readText(twoTankModel(3000.0, 1.1, extra)).planes[0], 0.0);
    ASSERT_EQ(p.slosh_bending_coupling, on);
    const SecondOrderEquations eq = buildEquations(p);
    const Eigen::MatrixXd reference = massFromKineticEnergy(p, on);
    const double scale = reference.cwiseAbs().maxCoeff();
    EXPECT_LE((eq.mass - reference).cwiseAbs().maxCoeff(), kAssembly * scale) << "on = " << on;
    EXPECT_LE((eq.mass - eq.mass.transpose()).cwiseAbs().maxCoeff(), kAssembly * scale);
    const Eigen::LLT<Eigen::MatrixXd> llt(eq.mass);
    EXPECT_EQ(llt.info(), Eigen::Success) << "positive definite";
  }
}

// The default is on; off is the former form, and with phi = 0 at every tank both are the same.
TEST(SloshBending, DefaultOnAndZeroModeShapeAtTheTanksEqualsOff) {
  const FrozenPlane on = evaluate(readText(twoTankModel(3000.0, 1.1)).planes[0], 0.0);
  EXPECT_TRUE(on.slosh_bending_coupling);
  FrozenPlane flat = on;
  for (FrozenMode& m : flat.bending) {
    for (double& phi : m.phi_slosh) phi = 0.0;
  }
  FrozenPlane flat_off = flat;
  flat_off.slosh_bending_coupling = false;
  const SecondOrderEquations a = buildEquations(flat);
  const SecondOrderEquations b = buildEquations(flat_off);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.stiffness, b.stiffness);
  EXPECT_EQ(a.damping, b.damping);
}

/// The airframe eigenvalue closest to j omega.
std::complex<double> poleNear(const FrozenPlane& p, double omega) {
  const StateSpace s = airframeStateSpace(buildEquations(p));
  const Eigen::EigenSolver<Eigen::MatrixXd> es(s.A);
  std::complex<double> best = es.eigenvalues()(0);
  for (Eigen::Index i = 0; i < es.eigenvalues().size(); ++i) {
    const std::complex<double> l = es.eigenvalues()(i);
    if (std::abs(l - std::complex<double>(0.0, omega)) <
        std::abs(best - std::complex<double>(0.0, omega))) {
      best = l;
    }
  }
  return best;
}

// A slosh mass m (spring to the tank, frequency omega_s) seen by the tank wall at frequency w
// is the mass m omega_s^2 / (omega_s^2 - w^2); on the mode (phi at the tank, M) it moves
// omega^2 by -omega_i^2 m phi^2 omega_s^2 / (M (omega_s^2 - omega_i^2)) to first order in m.
// Without the bending share the wall sees only the relative part m w^2 / (omega_s^2 - w^2).
TEST(SloshBending, TinySloshMassMovesTheBendingPoleAsFirstOrderPerturbationTheory) {
  const double m = 0.01;
  const double phi = 1.1;
  const std::string one_mode = fmt::format(
      "  slosh: [{{name: a, mass: {}, station: 30.0, omega: {}, damping: 0.0}}]\n"
      "  bending:\n"
      "    - {{name: b1, omega: {}, damping: 0.0, generalized_mass: {},\n"
      "       at: {{gimbal: {{phi: 0.0, sigma: 0.0}}, attitude: {{sigma: 0.0}}, rate: {{sigma: "
      "0.0}},\n"
      "            a: {{phi: {}, sigma: 0.0}}}}}}\n",
      m, kSloshOmega, kBendingOmega, kGeneralizedMass, phi);
  const double wi2 = kBendingOmega * kBendingOmega;
  const double ws2 = kSloshOmega * kSloshOmega;
  const double ratio = m * phi * phi / kGeneralizedMass;
  for (const bool on : {true, false}) {
    const std::string text =
        rigidVehicle(one_mode + (on ? "" : "  slosh_bending_coupling: false\n"));
    const FrozenPlane p = evaluate(readText(text).planes[0], 0.0);
    const double seen_mass = on ? ws2 / (ws2 - wi2) : wi2 / (ws2 - wi2);
    const double expected = std::sqrt(wi2 * (1.0 - ratio * seen_mass));
    const std::complex<double> pole = poleNear(p, kBendingOmega);
    EXPECT_NEAR(pole.imag(), expected, kPerturbation * kBendingOmega) << "on = " << on;
    EXPECT_NEAR(pole.real(), 0.0, kPerturbation * kBendingOmega);
  }
}

// The coupled form with a CG offset keeps the mass matrix symmetric positive definite with the
// bending share on (the roll row's m_j phi_i entries and their transpose).
TEST(SloshBending, CoupledMassMatrixWithCgOffsetIsSymmetric) {
  const FrozenPlane p = evaluate(readText(twoTankModel(3000.0, 1.1)).planes[0], 0.0);
  FrozenPlane yaw = p;
  yaw.plane = Plane::kYaw;
  RollChannel roll;
  roll.inertia_kg_m2 = 2.0e5;
  roll.control_moment_n_m_per_rad = 1.0e6;
  CouplingTerms k;
  k.cg_offset_y_m = 0.08;
  k.cg_offset_z_m = -0.05;
  const CoupledEquations c = buildCoupledEquations(p, yaw, roll, k);
  const double scale = c.mass.cwiseAbs().maxCoeff();
  EXPECT_LE((c.mass - c.mass.transpose()).cwiseAbs().maxCoeff(), kAssembly * scale);
  EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(c.mass).info(), Eigen::Success);
  // The roll row's entry of pitch mode b1 is arm (-y_cg) times sum m_j phi_1(x_j).
  const double share = 3000.0 * 1.1 + 2000.0 * -0.4;
  const int q1 = c.pitch_offset + 2 + 2;
  EXPECT_NEAR(c.mass(c.roll_index, q1), -0.08 * share, kAssembly * scale);
}

}  // namespace
}  // namespace lvstab::flight
