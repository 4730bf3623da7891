// The gravity terms of the seed's eqs 71-76 in the coupled form (docs/flight.md "Gravity
// terms"): off and theta_0 = 0 leave every matrix identical; on, the one surviving entry
// (the yaw translation's -m g sin(theta_0) phi) against a second derivation written here (the
// body-fixed forces that hold the steady path against the lateral gravity, rotated by a small
// roll with Eigen's rotations) and against the closed-form motion of a rigid body with only
// the roll and the yaw translation; the sign at theta_0 = 90 deg from the rolled gravity.
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <unsupported/Eigen/MatrixFunctions>

#include "flight_test_support.h"
#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/coupled_equations.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

using ::testing::HasSubstr;
using testing::readError;
using testing::readText;
using testing::rigidVehicle;

constexpr double kRelative = 1e-12;          // matrix entries and motions, relative to their scale
constexpr double kVehicleMassKg = 100000.0;  // rigidVehicle
constexpr double kDegToRad = std::numbers::pi / 180.0;

FrozenPlane rigidPlane(Plane plane) {
  FrozenPlane p = evaluate(readText(rigidVehicle("")).planes[0], 0.0);
  p.plane = plane;
  return p;
}

RollChannel freeRoll() {
  RollChannel roll;
  roll.inertia_kg_m2 = 3.0e5;
  return roll;
}

CoupledEquations build(const CouplingTerms& k) {
  return buildCoupledEquations(rigidPlane(Plane::kPitch), rigidPlane(Plane::kYaw), freeRoll(), k);
}

CouplingTerms withAngle(double theta0_rad, double g_m_s2 = kStandardGravityMS2) {
  CouplingTerms k;
  k.axis_angle_from_vertical_rad = theta0_rad;
  k.gravity_m_s2 = g_m_s2;
  return k;
}

void expectIdentical(const CoupledEquations& a, const CoupledEquations& b) {
  EXPECT_EQ(a.coordinates, b.coordinates);
  EXPECT_EQ(a.mass, b.mass);
  EXPECT_EQ(a.damping, b.damping);
  EXPECT_EQ(a.stiffness, b.stiffness);
  EXPECT_EQ(a.b_command, b.b_command);
  EXPECT_EQ(a.b_command_ddot, b.b_command_ddot);
  EXPECT_EQ(a.b_wind, b.b_wind);
}

/// Second derivation: in the steady state the lateral gravity m g (0, 0, -sin theta_0) (body
/// axes, the body turned by theta_0 about +y from the vertical) is held by body-fixed forces
/// f = -m g_lateral. A roll phi about +x turns them with the body, R_x(phi) f; the reference
/// frame's force per unit phi is d/dphi R_x(phi) f at 0 = e_x x f (checked against the finite
/// rotation). Returns the body-y force per radian of roll.
double rolledHoldingForcePerRad(double theta0_rad, double g_m_s2, double mass_kg) {
  const Eigen::Vector3d up_reference = Eigen::Vector3d::UnitX();  // vertical ascent: x up
  const Eigen::Matrix3d body_to_reference =
      Eigen::AngleAxisd(theta0_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d gravity_body =
      body_to_reference.transpose() * (-mass_kg * g_m_s2 * up_reference);
  const Eigen::Vector3d holding(0.0, -gravity_body.y(), -gravity_body.z());  // lateral only
  return Eigen::Vector3d::UnitX().cross(holding).y();
}

TEST(FlightGravityTerms, OffAndVerticalAreTheCouplingFreeEquations) {
  const CoupledEquations off = build(CouplingTerms{});
  expectIdentical(build(withAngle(0.0)), off);
  expectIdentical(build(withAngle(0.0, 3.71)), off);  // g alone changes nothing
}

TEST(FlightGravityTerms, OnlyTheYawRowsRollColumnChanges) {
  const CoupledEquations off = build(CouplingTerms{});
  for (const double theta0_deg : {10.0, 45.0, 90.0, 135.0, -30.0}) {
    const double theta0 = theta0_deg * kDegToRad;
    const CoupledEquations on = build(withAngle(theta0));
    EXPECT_EQ(on.mass, off.mass);
    EXPECT_EQ(on.damping, off.damping);
    EXPECT_EQ(on.b_command, off.b_command);
    Eigen::MatrixXd difference = on.stiffness - off.stiffness;
    const double entry = difference(on.yaw_offset, on.roll_index);
    // The force on the row is -K phi.
    const double expected = -rolledHoldingForcePerRad(theta0, kStandardGravityMS2, kVehicleMassKg);
    const double scale = kVehicleMassKg * kStandardGravityMS2;
    EXPECT_NEAR(entry, expected, kRelative * scale) << theta0_deg;
    difference(on.yaw_offset, on.roll_index) = 0.0;
    EXPECT_EQ(difference.norm(), 0.0) << theta0_deg;  // nothing else, no roll-row entry
  }
}

TEST(FlightGravityTerms, TheHoldingForceDerivativeIsTheFiniteRotations) {
  // The derivation's derivative against the finite rotation's central difference.
  const double theta0 = 60.0 * kDegToRad;
  const double f_lateral = kVehicleMassKg * kStandardGravityMS2 * std::sin(theta0);
  const Eigen::Vector3d holding(0.0, 0.0, f_lateral);
  constexpr double kStepRad = 1e-4;
  const double difference =
      ((Eigen::AngleAxisd(kStepRad, Eigen::Vector3d::UnitX()) * holding).y() -
       (Eigen::AngleAxisd(-kStepRad, Eigen::Vector3d::UnitX()) * holding).y()) /
      (2 * kStepRad);
  constexpr double kCentralDifferenceRelative = 1e-8;  // (step^2)/6
  EXPECT_NEAR(rolledHoldingForcePerRad(theta0, kStandardGravityMS2, kVehicleMassKg), difference,
              kCentralDifferenceRelative * f_lateral);
}

TEST(FlightGravityTerms, RigidRollAndYawTranslationMoveAsTheClosedForm) {
  // A rigid body, no aerodynamics, no commands, a free roll axis held at phi_0: the yaw
  // translation alone feels m yddot = -m g sin(theta_0) phi_0, so y(t) = -g sin(theta_0) phi_0
  // t^2 / 2 while psi, theta, z stay 0 (exp(A t) of the airframe against the closed form).
  const double theta0 = 70.0 * kDegToRad;
  constexpr double kG = 9.81;
  constexpr double kPhi0Rad = 0.02;
  constexpr double kTimeS = 3.0;
  const CoupledEquations eq = build(withAngle(theta0, kG));
  const StateSpace s = coupledAirframeStateSpace(eq);
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(s.A.rows());
  x0(eq.roll_index) = kPhi0Rad;
  const Eigen::MatrixXd propagator = (s.A * kTimeS).exp();
  const Eigen::VectorXd x = propagator * x0;
  const double y_expected = -0.5 * kG * std::sin(theta0) * kPhi0Rad * kTimeS * kTimeS;
  EXPECT_NEAR(x(eq.yaw_offset), y_expected, kRelative * std::abs(y_expected) * 10);
  const int n = eq.size();
  EXPECT_NEAR(x(n + eq.yaw_offset), y_expected * 2 / kTimeS, kRelative * std::abs(y_expected) * 10);
  EXPECT_NEAR(x(eq.roll_index), kPhi0Rad, kRelative * kPhi0Rad);
  for (const int i : {eq.pitch_offset, eq.pitch_offset + 1, eq.yaw_offset + 1}) {
    EXPECT_NEAR(x(i), 0.0, kRelative * kPhi0Rad) << eq.coordinates[static_cast<std::size_t>(i)];
  }
}

TEST(FlightGravityTerms, HorizontalVehicleRolledMovesTowardsTheRolledGravity) {
  // theta_0 = 90 deg: the vehicle flies horizontally, the vertical is body +z and gravity is
  // -g along body z, held by the body-fixed lift/thrust m g along +z. A roll phi > 0 about +x
  // turns body +y up (towards the vertical), so in body axes gravity gains -g phi along +y
  // (R_x(phi)^T g): the vehicle accelerates towards -y, yddot = -g phi, the side that went down.
  const CoupledEquations eq = build(withAngle(90.0 * kDegToRad));
  const StateSpace s = coupledAirframeStateSpace(eq);
  const int n = eq.size();
  const Eigen::Vector3d gravity_body(0.0, 0.0, -kStandardGravityMS2);
  constexpr double kPhiRad = 1e-3;
  const double rolled_y =
      (Eigen::AngleAxisd(kPhiRad, Eigen::Vector3d::UnitX()).inverse() * gravity_body).y();
  EXPECT_LT(rolled_y, 0.0);
  const double acceleration = s.A(n + eq.yaw_offset, eq.roll_index) * kPhiRad;
  EXPECT_LT(acceleration, 0.0);
  EXPECT_NEAR(acceleration, -kStandardGravityMS2 * kPhiRad,
              kRelative * kStandardGravityMS2 * kPhiRad);
  // The finite rotation's sin(phi) against the linear phi: relative phi^2 / 6.
  const double small_angle_relative = kPhiRad * kPhiRad;
  EXPECT_NEAR(acceleration, rolled_y, small_angle_relative * kStandardGravityMS2 * kPhiRad);
}

/// A coupled model built from rigidVehicle's plane (both planes identical), with `couplings`.
std::string coupledText(const std::string& couplings) {
  std::string plane = rigidVehicle("");
  plane.erase(0, std::string("flight:\n").size());
  std::string indented;
  std::size_t start = 0;
  while (start < plane.size()) {
    const std::size_t end = plane.find('\n', start);
    indented += "  " + plane.substr(start, end - start + 1);
    start = end + 1;
  }
  return "flight:\n  coupled: true\n" + couplings +
         "  roll:\n    inertia: 3.0e5\n    control_moment: 2.0e6\n"
         "    autopilot: {k_phi: 1.0, k_phi_dot: 0.5}\n    actuator: {omega: 40.0, damping: 0.7}\n"
         "  pitch:\n" +
         indented + "  yaw:\n" + indented;
}

TEST(FlightGravityTerms, ModelFileKeysTablesAndProblems) {
  const FlightModel none = readText(coupledText(""));
  const FrozenCoupled f0 = evaluateCoupled(none, 0.0);
  EXPECT_EQ(f0.couplings.axis_angle_from_vertical_rad, 0.0);
  EXPECT_EQ(f0.couplings.gravity_m_s2, kStandardGravityMS2);
  const FlightModel m = readText(
      coupledText("  couplings:\n"
                  "    axis_angle_from_vertical_deg: {time: [0.0, 100.0], value: [0.0, 60.0]}\n"
                  "    gravity: 9.7\n"));
  const FrozenCoupled f = evaluateCoupled(m, 50.0);
  EXPECT_NEAR(f.couplings.axis_angle_from_vertical_rad, 30.0 * kDegToRad, 1e-15);
  EXPECT_EQ(f.couplings.gravity_m_s2, 9.7);
  const CoupledEquations eq = buildCoupledEquations(f.pitch, f.yaw, f.roll, f.couplings);
  EXPECT_NEAR(eq.stiffness(eq.yaw_offset, eq.roll_index), kVehicleMassKg * 9.7 * 0.5,
              kRelative * kVehicleMassKg * 9.7);
  ASSERT_TRUE(m.coupled->timeRange().has_value());
  EXPECT_EQ(m.coupled->timeRange()->second, 100.0);
  EXPECT_THAT(readError(coupledText("  couplings: {gravity: -9.8}\n")),
              HasSubstr("flight.couplings.gravity"));
  EXPECT_THAT(readError(coupledText("  couplings: {axis_angle_from_vertical_deg: 1000.0}\n")),
              HasSubstr("flight.couplings.axis_angle_from_vertical_deg"));
  EXPECT_THAT(readError(coupledText("  couplings: {axis_angle_from_vertical_deg: abc}\n")),
              HasSubstr("flight.couplings.axis_angle_from_vertical_deg"));
}

TEST(FlightGravityTerms, TheProgramReportsTheAngleAndGravity) {
  const auto dir = lvstab::testing::makeTempDir("flight_gravity_cli");
  const auto model = dir / "gravity.yaml";
  {
    // The shipped coupled example with the gravity terms on.
    std::ifstream in(lvstab::testing::sourcePath("examples/flight_coupled.yaml"));
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string anchor = "  couplings:\n";
    const std::size_t at = yaml.find(anchor);
    ASSERT_NE(at, std::string::npos);
    yaml.insert(at + anchor.size(), "    axis_angle_from_vertical_deg: 45.0\n    gravity: 9.7\n");
    std::ofstream out(model);
    out << yaml;
  }
  const auto json_path = dir / "out.json";
  const lvstab::testing::ProgramRun run = lvstab::testing::runLvstab(
      {"flight", model.string(), "--time", "60", "--json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("axis from the vertical 45"));
  std::ifstream in(json_path);
  const nlohmann::json j = nlohmann::json::parse(in);
  constexpr double kDegreesRoundTrip = 1e-12;  // deg -> rad -> deg, relative
  EXPECT_NEAR(j["couplings"]["axis_angle_from_vertical_deg"].get<double>(), 45.0,
              kDegreesRoundTrip * 45.0);
  EXPECT_EQ(j["couplings"]["gravity_m_s2"].get<double>(), 9.7);
}

}  // namespace
}  // namespace lvstab::flight
