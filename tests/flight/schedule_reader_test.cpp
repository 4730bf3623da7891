#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "flight_test_support.h"
#include "lvstab/core/error.h"

namespace lvstab::flight {
namespace {

using ::testing::HasSubstr;
using testing::readError;
using testing::readText;
using testing::rigidVehicle;

constexpr double kExact = 1e-12;

TEST(Scheduled, LinearInterpolationAndEnds) {
  const Scheduled s = Scheduled::table({0.0, 10.0, 20.0}, {1.0, 3.0, 2.0}, "flight.x");
  EXPECT_NEAR(s.at(0.0), 1.0, kExact);
  EXPECT_NEAR(s.at(5.0), 2.0, kExact);
  EXPECT_NEAR(s.at(15.0), 2.5, kExact);
  EXPECT_NEAR(s.at(20.0), 2.0, kExact);
  EXPECT_TRUE(s.isTable());
  EXPECT_EQ(s.timeRange().first, 0.0);
  EXPECT_EQ(s.timeRange().second, 20.0);
  const Scheduled c = Scheduled::constant(7.0, "flight.c");
  EXPECT_FALSE(c.isTable());
  EXPECT_EQ(c.at(-1e9), 7.0);
}

TEST(Scheduled, TimeOutsideTableNamesTheField) {
  const Scheduled s = Scheduled::table({0.0, 10.0}, {1.0, 3.0}, "flight.vehicle.mass", "v.yaml");
  try {
    (void)s.at(10.5);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("v.yaml: flight.vehicle.mass"));
    EXPECT_THAT(e.what(), HasSubstr("10.5 s is outside the table [0, 10] s"));
  }
}

TEST(Scheduled, TimesMustIncrease) {
  EXPECT_THROW((void)Scheduled::table({0.0, 0.0}, {1.0, 2.0}, "p"), InputError);
  EXPECT_THROW((void)Scheduled::table({0.0, 1.0}, {1.0}, "p"), InputError);
}

TEST(FlightReader, ReadsRigidVehicleAndEvaluates) {
  const FlightModel m = readText(rigidVehicle(""));
  ASSERT_EQ(m.planes.size(), 1u);
  const FrozenPlane f = evaluate(m.planes[0], 0.0);
  EXPECT_NEAR(f.l_c_m, 20.0, kExact);
  EXPECT_NEAR(f.muC(), 1.5e6 * 20.0 / 4.0e6, kExact);
  EXPECT_NEAR(f.x_attitude_m, 5.0, kExact);
}

TEST(FlightReader, CgOffsetGivesTheTrimGimbalAngle) {
  std::string text = rigidVehicle("");
  text.replace(text.find("cg_station: 20.0}"), 17, "cg_station: 20.0, cg_offset: 0.02}");
  const FrozenPlane f = evaluate(readText(text).planes[0], 0.0);
  // Moment balance T_c l_c delta = F z_cg (F = T_c here).
  EXPECT_NEAR(f.trimGimbalAngle(), 1.5e6 * 0.02 / (1.5e6 * 20.0), kExact);
}

TEST(FlightReader, TableValuesInterpolateThroughEvaluate) {
  std::string text = rigidVehicle("");
  text.replace(text.find("inertia: 4.0e6"), 14, "inertia: {time: [0, 100], value: [4.0e6, 2.0e6]}");
  const FlightModel m = readText(text);
  const FrozenPlane f = evaluate(m.planes[0], 50.0);
  EXPECT_NEAR(f.inertia_kg_m2, 3.0e6, 1e-6);
  ASSERT_TRUE(m.planes[0].timeRange().has_value());
  EXPECT_EQ(m.planes[0].timeRange()->second, 100.0);
  try {
    (void)evaluate(m.planes[0], 120.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("flight.vehicle.inertia"));
    EXPECT_THAT(e.what(), HasSubstr("outside the table [0, 100]"));
  }
}

TEST(FlightReader, NegativeInertiaIsAnErrorWithPath) {
  std::string text = rigidVehicle("");
  text.replace(text.find("inertia: 4.0e6"), 14, "inertia: -4.0e6");
  const std::string err = readError(text);
  EXPECT_THAT(err, HasSubstr("bad.yaml:2:"));
  EXPECT_THAT(err, HasSubstr("flight.vehicle.inertia"));
  EXPECT_THAT(err, HasSubstr("-4"));
}

TEST(FlightReader, NegativeInertiaInATableIsAnError) {
  std::string text = rigidVehicle("");
  text.replace(text.find("inertia: 4.0e6"), 14, "inertia: {time: [0, 1], value: [1.0e6, -2.0]}");
  const std::string err = readError(text);
  EXPECT_THAT(err, HasSubstr("flight.vehicle.inertia.value"));
  EXPECT_THAT(err, HasSubstr("value[1]: expected a positive number"));
}

TEST(FlightReader, TimesNotIncreasingIsAnError) {
  std::string text = rigidVehicle("");
  text.replace(text.find("inertia: 4.0e6"), 14, "inertia: {time: [0, 5, 5], value: [1, 2, 3]}");
  const std::string err = readError(text);
  EXPECT_THAT(err, HasSubstr("flight.vehicle.inertia.time"));
  EXPECT_THAT(err, HasSubstr("strictly increasing: time[2] = 5 after time[1] = 5"));
}

TEST(FlightReader, UnknownKeyIsAnError) {
  const std::string err = readError(rigidVehicle("  windd: {}\n"));
  EXPECT_THAT(err, HasSubstr("windd"));
  EXPECT_THAT(err, HasSubstr("flight"));
}

TEST(FlightReader, MissingStationDataForAModeIsAnError) {
  const std::string err =
      readError(rigidVehicle("  bending:\n"
                             "    - name: first\n"
                             "      omega: 20.0\n"
                             "      damping: 0.01\n"
                             "      generalized_mass: 1000.0\n"
                             "      at:\n"
                             "        gimbal: {phi: 1.0, sigma: -0.1}\n"
                             "        attitude: {sigma: 0.05}\n"));
  EXPECT_THAT(err, HasSubstr("flight.bending[0].at"));
  EXPECT_THAT(err, HasSubstr("missing station data for mode `first` at `rate` (expected sigma)"));
}

TEST(FlightReader, MissingSigmaAtTheGimbalIsAnError) {
  const std::string err = readError(rigidVehicle(
      "  bending:\n"
      "    - {name: b1, omega: 20.0, damping: 0.01, generalized_mass: 1000.0,\n"
      "       at: {gimbal: {phi: 1.0}, attitude: {sigma: 0.05}, rate: {sigma: 0.05}}}\n"));
  EXPECT_THAT(err, HasSubstr("flight.bending[0].at.gimbal"));
  EXPECT_THAT(err, HasSubstr("sigma"));
}

TEST(FlightReader, SloshStationIsRequiredInEveryMode) {
  const std::string err = readError(rigidVehicle(
      "  slosh: [{name: lox, mass: 1000.0, station: 25.0, omega: 3.0, damping: 0.01}]\n"
      "  bending:\n"
      "    - {name: b1, omega: 20.0, damping: 0.01, generalized_mass: 1000.0,\n"
      "       at: {gimbal: {phi: 1.0, sigma: 0.1}, attitude: {sigma: 0.05}, rate: {sigma: "
      "0.05}}}\n"));
  EXPECT_THAT(err, HasSubstr("missing station data for mode `b1` at `lox`"));
}

TEST(FlightReader, FilterWithRightHalfPlanePoleIsAnError) {
  const std::string err = readError(
      rigidVehicle("  autopilot:\n"
                   "    k_theta: 1.0\n"
                   "    k_theta_dot: 0.3\n"
                   "    filter:\n"
                   "      - {numerator: [1.0, 0.0, 400.0], denominator: [1.0, -5.0, 400.0]}\n"));
  EXPECT_THAT(err, HasSubstr("flight.autopilot.filter[0].denominator"));
  EXPECT_THAT(err, HasSubstr("right half-plane"));
}

TEST(FlightReader, FilterPoleDampingMustBePositive) {
  const std::string err =
      readError(rigidVehicle("  autopilot:\n"
                             "    k_theta: 1.0\n"
                             "    k_theta_dot: 0.3\n"
                             "    filter:\n"
                             "      - zero: {omega: 20.0, damping: -0.2}\n"
                             "        pole: {omega: 20.0, damping: -0.5}\n"));
  EXPECT_THAT(err, HasSubstr("flight.autopilot.filter[0].pole.damping"));
  EXPECT_THAT(err, HasSubstr("right half-plane"));
}

TEST(FlightReader, GimbalForwardOfTheCgIsAnErrorAtEvaluation) {
  std::string text = rigidVehicle("");
  text.replace(text.find("gimbal_station: 0.0"), 19, "gimbal_station: 30.0");
  const FlightModel m = readText(text);
  try {
    (void)evaluate(m.planes[0], 0.0);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("flight.propulsion.gimbal_station"));
    EXPECT_THAT(e.what(), HasSubstr("aft of the CG"));
  }
}

TEST(FlightReader, SloshFrequencyNeedsExactlyOneSource) {
  const std::string err = readError(rigidVehicle(
      "  slosh: [{name: lox, mass: 1000.0, station: 25.0, omega: 3.0, pendulum_length: 1.0,\n"
      "           damping: 0.01}]\n"));
  EXPECT_THAT(err, HasSubstr("flight.slosh[0]"));
  EXPECT_THAT(err, HasSubstr("exactly one of"));
}

TEST(FlightEquationsInput, SloshHeavierThanTheVehicleIsInconsistent) {
  const FlightModel m = readText(rigidVehicle(
      "  slosh: [{name: s, mass: 2.0e5, station: 25.0, omega: 3.0, damping: 0.01}]\n"));
  const FrozenPlane p = evaluate(m.planes[0], 0.0);
  try {
    (void)airframeStateSpace(buildEquations(p));
    FAIL() << "no error";
  } catch (const ModelInconsistencyError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not symmetric positive definite"));
  }
}

TEST(FlightReader, PitchAndYawPlanes) {
  const std::string plane =
      "    form: coefficients\n"
      "    coefficients: {velocity: 400, mu_alpha: 1.0, mu_c: 4.0, a1: -0.01, a3: 10, a4: -12,\n"
      "                   gimballed_thrust: 1.0e6}\n"
      "    actuator: {omega: 60.0, damping: 0.7}\n"
      "    autopilot: {k_theta: 1.0, k_theta_dot: 0.3}\n";
  const FlightModel m = readText("flight:\n  pitch:\n" + plane + "  yaw:\n" + plane);
  ASSERT_EQ(m.planes.size(), 2u);
  EXPECT_EQ(m.planes[1].plane, Plane::kYaw);
  EXPECT_NE(m.find(Plane::kYaw), nullptr);
  EXPECT_EQ(m.planes[0].form, Form::kCoefficients);
}

TEST(FlightReader, MuAlphaGivenDirectlyPlacesTheCentreOfPressure) {
  const FlightModel m =
      readText(rigidVehicle("", "{velocity: 400.0, normal_force_slope: 5.0e5, mu_alpha: 1.5}"));
  const FrozenPlane p = evaluate(m.planes[0], 0.0);
  EXPECT_NEAR(p.muAlpha(), 1.5, 1e-12);
  EXPECT_NEAR(p.x_cp_m, 1.5 * 4.0e6 / 5.0e5, 1e-9);
  const std::string err =
      readError(rigidVehicle("",
                             "{velocity: 400.0, normal_force_slope: 5.0e5, mu_alpha: 1.5, "
                             "center_of_pressure: 30.0}"));
  EXPECT_THAT(err, HasSubstr("flight.aero"));
  EXPECT_THAT(err, HasSubstr("exactly one of `center_of_pressure`"));
}

TEST(FlightReader, CoefficientFormRejectsSlosh) {
  const std::string err = readError(
      "flight:\n"
      "  form: coefficients\n"
      "  coefficients: {velocity: 400, mu_alpha: 1.0, mu_c: 4.0, a1: -0.01, a3: 10, a4: -12,\n"
      "                 gimballed_thrust: 1.0e6}\n"
      "  slosh: []\n"
      "  actuator: {omega: 60.0, damping: 0.7}\n"
      "  autopilot: {k_theta: 1.0, k_theta_dot: 0.3}\n");
  EXPECT_THAT(err, HasSubstr("slosh"));
  EXPECT_THAT(err, HasSubstr("unknown"));
}

}  // namespace
}  // namespace lvstab::flight
