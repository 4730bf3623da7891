// Multi-engine TVC mixing (flight.engines, tvc_mixing; docs/flight.md "Engines and TVC mixing"):
// one engine on the axis reproduces the plane form exactly, a cross of four engines gives the
// closed-form T_c, T_s and M_r = sum T_k r_k, an engine out changes them (and adds the cross
// terms) as the closed form says, bad input is an error naming the fields, and the shipped
// example gives the results of the coupled example, whose numbers it reproduces.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "flight_test_support.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

using ::testing::HasSubstr;
using testing::readError;
using testing::readText;

/// Sums of a few thrusts and arms against their closed form, relative to the largest term.
constexpr double kSum = 1e-14;
/// Results of two CLI runs whose models differ by the round-off of those sums.
constexpr double kSameResult = 1e-9;

constexpr double kThrust = 5.0e5;  // N per engine
constexpr double kRadius = 1.2;    // m

/// A physical plane (the engine part given by `propulsion` and `top`).
std::string plane(const std::string& propulsion) {
  return "    vehicle: {mass: 1.5e5, inertia: 5.0e6, cg_station: 20.0}\n"
         "    aero: {velocity: 420.0, normal_force_slope: 6.3e5, center_of_pressure: 30.0, drag: "
         "1.0e5}\n"
         "    propulsion: " +
         propulsion +
         "\n"
         "    bending:\n"
         "      - {name: first, omega: 25.0, damping: 0.01, generalized_mass: 2.0e4,\n"
         "         at: {gimbal: {phi: 1.0, sigma: -0.09}, center_of_pressure: {phi: -0.2},\n"
         "              attitude: {sigma: 0.03}, rate: {sigma: 0.03}}}\n"
         "    actuator: {omega: 60.0, damping: 0.7, delay: 0.015}\n"
         "    sensors: {attitude: {station: 25.0}, rate: {station: 25.0}}\n"
         "    autopilot: {k_theta: 1.2, k_theta_dot: 0.45}\n";
}

/// Both planes, coupled, with `engines` (a YAML list) under the standard mixing or `mixing`.
std::string coupledModel(const std::string& engines, const std::string& mixing = "standard",
                         const std::string& roll_extra = "") {
  return "flight:\n"
         "  coupled: true\n"
         "  tvc_mixing: " +
         mixing + "\n  engines:\n" + engines + "  roll: {inertia: 3.0e5, " + roll_extra +
         "autopilot: {k_phi: 1.1, k_phi_dot: 0.53}, actuator: {omega: 40.0, damping: 0.7}}\n"
         "  pitch:\n" +
         plane("{gimbal_station: 0.0}") + "  yaw:\n" + plane("{gimbal_station: 0.0}");
}

/// Four engines in a cross at kRadius: +y, +z, -y, -z, thrusts t1..t4, gimbals g1..g4.
std::string cross(double t1, double t2, double t3, double t4, const std::string& g13 = "both",
                  const std::string& g24 = "both") {
  auto row = [](const char* name, double t, double y, double z, const std::string& g) {
    return fmt::format("    - {{name: {}, thrust: {}, y: {}, z: {}, gimbal: {}}}\n", name, t, y, z,
                       g);
  };
  return row("e1", t1, kRadius, 0.0, g13) + row("e2", t2, 0.0, kRadius, g24) +
         row("e3", t3, -kRadius, 0.0, g13) + row("e4", t4, 0.0, -kRadius, g24);
}

struct Frozen {
  FrozenPlane pitch, yaw;
  double roll_moment = 0;
};

RollChannel rollChannel(double moment_n_m_per_rad) {
  RollChannel r;
  r.inertia_kg_m2 = 3.0e5;
  r.control_moment_n_m_per_rad = moment_n_m_per_rad;
  return r;
}

Frozen frozen(const std::string& text) {
  const FlightModel m = readText(text);
  EXPECT_TRUE(m.coupled.has_value());
  return {evaluate(*m.find(Plane::kPitch), 0.0), evaluate(*m.find(Plane::kYaw), 0.0),
          m.coupled->roll.control_moment_n_m_per_rad.at(0.0)};
}

// One engine on the axis, gimballed both ways: the plane form's T_c and engine terms exactly,
// so the same second-order equations entry for entry.
TEST(FlightEngines, OneEngineOnTheAxisReproducesThePlaneFormExactly) {
  const std::string direct =
      "flight:\n" + plane(
                        "{gimballed_thrust: 2.0e6, gimbal_station: 0.0, engine: {mass: 1500.0, "
                        "cg_from_gimbal: 0.8, inertia_about_gimbal: 2500.0}}");
  const std::string engines =
      "flight:\n"
      "  engines: [{name: main, thrust: 2.0e6, gimbal: both, mass: 1500.0, cg_from_gimbal: 0.8,\n"
      "             inertia_about_gimbal: 2500.0}]\n" +
      plane("{gimbal_station: 0.0}");
  auto unindent = [](std::string s) {
    std::string out;
    std::istringstream in(s);
    for (std::string line; std::getline(in, line);) {
      out += (line.rfind("    ", 0) == 0 ? line.substr(2) : line) + "\n";
    }
    return out;
  };
  const FrozenPlane a = evaluate(readText(unindent(direct)).planes[0], 0.0);
  const FrozenPlane b = evaluate(readText(unindent(engines)).planes[0], 0.0);
  EXPECT_EQ(a.gimballed_thrust_n, b.gimballed_thrust_n);
  EXPECT_EQ(a.fixed_thrust_n, b.fixed_thrust_n);
  EXPECT_EQ(a.engine_mass_kg * a.engine_l_e_m, b.engine_mass_kg * b.engine_l_e_m);
  EXPECT_EQ(a.engine_inertia_kg_m2, b.engine_inertia_kg_m2);
  const SecondOrderEquations ea = buildEquations(a);
  const SecondOrderEquations eb = buildEquations(b);
  EXPECT_EQ(ea.mass, eb.mass);
  EXPECT_EQ(ea.damping, eb.damping);
  EXPECT_EQ(ea.stiffness, eb.stiffness);
  EXPECT_EQ(ea.b_delta, eb.b_delta);
  EXPECT_EQ(ea.b_delta_ddot, eb.b_delta_ddot);
  EXPECT_EQ(a.tailWagsDogOmegaExact(), b.tailWagsDogOmegaExact());
}

// A cross, standard mixing: T_c of a plane = the thrust of the engines gimballed in it, the rest
// is T_s, and M_r = sum T_k r_k (each engine deflected along its tangent). Engines gimballed
// both ways, then the +-y pair in pitch only and the +-z pair in yaw only.
TEST(FlightEngines, CrossWithStandardMixingGivesTheClosedFormThrustAndRollMoment) {
  const double t1 = 4.0e5, t2 = 5.0e5, t3 = 4.0e5, t4 = 5.0e5;  // symmetric pairs
  const double total = t1 + t2 + t3 + t4;
  const double roll = (t1 + t2 + t3 + t4) * kRadius;
  {
    const Frozen f = frozen(coupledModel(cross(t1, t2, t3, t4)));
    EXPECT_NEAR(f.pitch.gimballed_thrust_n, total, kSum * total);
    EXPECT_NEAR(f.yaw.gimballed_thrust_n, total, kSum * total);
    EXPECT_NEAR(f.pitch.fixed_thrust_n, 0.0, kSum * total);
    EXPECT_NEAR(f.roll_moment, roll, kSum * roll);
  }
  {
    const Frozen f = frozen(coupledModel(cross(t1, t2, t3, t4, "pitch", "yaw")));
    EXPECT_NEAR(f.pitch.gimballed_thrust_n, t1 + t3, kSum * total);
    EXPECT_NEAR(f.pitch.fixed_thrust_n, t2 + t4, kSum * total);
    EXPECT_NEAR(f.yaw.gimballed_thrust_n, t2 + t4, kSum * total);
    EXPECT_NEAR(f.yaw.fixed_thrust_n, t1 + t3, kSum * total);
    EXPECT_NEAR(f.roll_moment, roll, kSum * roll);
    // The symmetric cross has no cross terms: no roll moment of a pitch or yaw command, no
    // lateral force of the roll command.
    const CoupledEquations c =
        buildCoupledEquations(f.pitch, f.yaw, rollChannel(f.roll_moment), CouplingTerms{});
    EXPECT_NEAR(c.b_command(c.roll_index, 0), 0.0, kSum * roll);
    EXPECT_NEAR(c.b_command(c.roll_index, 1), 0.0, kSum * roll);
    EXPECT_NEAR(c.b_command(c.pitch_offset, 2), 0.0, kSum * total);
    EXPECT_NEAR(c.b_command(c.yaw_offset, 2), 0.0, kSum * total);
    EXPECT_NEAR(c.b_command(c.roll_index, 2), roll, kSum * roll);
  }
}

// Engine e1 (+y) out: T_c = the three others in both planes, M_r = 3 T r; the pitch command's
// remaining -y engine gives the roll moment y F_z = -r T, the roll command's -y engine
// (deflected -1 rad/rad in pitch) the pitch force -T and the yaw command nothing in roll
// (the +-z engines cancel).
TEST(FlightEngines, EngineOutChangesThrustRollMomentAndCrossTermsAsTheClosedForm) {
  const Frozen f = frozen(coupledModel(cross(0.0, kThrust, kThrust, kThrust)));
  const double scale = 4.0 * kThrust * kRadius;
  EXPECT_NEAR(f.pitch.gimballed_thrust_n, 3.0 * kThrust, kSum * kThrust);
  EXPECT_NEAR(f.yaw.gimballed_thrust_n, 3.0 * kThrust, kSum * kThrust);
  EXPECT_NEAR(f.roll_moment, 3.0 * kThrust * kRadius, kSum * scale);
  const CoupledEquations c =
      buildCoupledEquations(f.pitch, f.yaw, rollChannel(f.roll_moment), CouplingTerms{});
  EXPECT_NEAR(c.b_command(c.roll_index, 0), -kRadius * kThrust, kSum * scale);
  EXPECT_NEAR(c.b_command(c.roll_index, 1), 0.0, kSum * scale);
  EXPECT_NEAR(c.b_command(c.roll_index, 2), 3.0 * kThrust * kRadius, kSum * scale);
  // The roll command's pitch-plane column is the plane's own column scaled by -T / T_c (no
  // engine mass here), at every coordinate of the block.
  const SecondOrderEquations pitch = buildEquations(f.pitch);
  for (int i = 0; i < pitch.size(); ++i) {
    EXPECT_NEAR(c.b_command(c.pitch_offset + i, 2), -pitch.b_delta(i) / 3.0,
                kSum * pitch.b_delta.cwiseAbs().maxCoeff())
        << pitch.coordinates[static_cast<std::size_t>(i)];
    EXPECT_NEAR(c.b_command(c.yaw_offset + i, 2), 0.0, kSum * pitch.b_delta.cwiseAbs().maxCoeff());
  }
}

// Explicit mixing: each engine's [pitch gimbal, yaw gimbal] deflection per rad of command.
TEST(FlightEngines, ExplicitMixingIsUsedAsGiven) {
  const std::string engines =
      "    - {name: a, thrust: 6.0e5, y: 1.0, gimbal: pitch, mixing: {pitch: [1.0, 0.0], roll: "
      "[0.5, 0.0]}}\n"
      "    - {name: b, thrust: 4.0e5, z: 2.0, gimbal: yaw, mixing: {yaw: [0.0, 1.0], roll: [0.0, "
      "0.25]}}\n";
  const Frozen f = frozen(coupledModel(engines, "explicit"));
  EXPECT_NEAR(f.pitch.gimballed_thrust_n, 6.0e5, kSum * 1e6);
  EXPECT_NEAR(f.yaw.gimballed_thrust_n, 4.0e5, kSum * 1e6);
  const double roll = 6.0e5 * 1.0 * 0.5 + 4.0e5 * 2.0 * 0.25;
  EXPECT_NEAR(f.roll_moment, roll, kSum * roll);
}

// The thrust tables give M_r as a table on their times (linear in each thrust: exact).
TEST(FlightEngines, ThrustTablesGiveTheRollMomentAtEveryTime) {
  const std::string engines =
      "    - {name: a, thrust: {time: [0.0, 100.0], value: [4.0e5, 6.0e5]}, y: 1.5, gimbal: both}\n"
      "    - {name: b, thrust: {time: [0.0, 50.0, 100.0], value: [5.0e5, 5.0e5, 3.0e5]}, y: -1.5, "
      "gimbal: both}\n";
  const FlightModel m = readText(coupledModel(engines));
  for (const double t : {0.0, 25.0, 50.0, 75.0, 100.0}) {
    const double ta = 4.0e5 + 2.0e5 * t / 100.0;
    const double tb = t <= 50.0 ? 5.0e5 : 5.0e5 - 2.0e5 * (t - 50.0) / 50.0;
    const double expected = (ta + tb) * 1.5;
    EXPECT_NEAR(m.coupled->roll.control_moment_n_m_per_rad.at(t), expected, kSum * 1e7) << t;
    EXPECT_NEAR(evaluate(*m.find(Plane::kPitch), t).gimballed_thrust_n, ta + tb, kSum * 1e7);
  }
}

TEST(FlightEngines, BadInputIsAnErrorNamingTheFields) {
  // A command no engine produces.
  EXPECT_THAT(readError(coupledModel(cross(kThrust, kThrust, kThrust, kThrust, "pitch", "pitch"))),
              HasSubstr("the yaw command deflects no engine's yaw gimbal"));
  const std::string on_axis = "    - {name: a, thrust: 1.0e6, gimbal: both}\n";
  EXPECT_THAT(readError(coupledModel(on_axis)),
              HasSubstr("the roll command deflects no engine off the vehicle axis"));
  EXPECT_THAT(readError(coupledModel("    - {name: a, thrust: 1.0e6, y: 1.0, gimbal: both, "
                                     "mixing: {pitch: [1.0, 0.0], roll: [1.0, 0.0]}}\n",
                                     "explicit")),
              HasSubstr("the yaw command deflects no engine's yaw gimbal"));
  // A deflection of a gimbal the engine lacks; mixing without `explicit`.
  EXPECT_THAT(readError(coupledModel("    - {name: a, thrust: 1.0e6, y: 1.0, gimbal: pitch, "
                                     "mixing: {pitch: [1.0, 0.5]}}\n",
                                     "explicit")),
              HasSubstr("engine `a` has no yaw gimbal: expected 0 for its yaw-gimbal deflection"));
  EXPECT_THAT(readError(coupledModel("    - {name: a, thrust: 1.0e6, y: 1.0, gimbal: both, "
                                     "mixing: {pitch: [1.0, 0.0]}}\n")),
              HasSubstr("`mixing` is used only with `tvc_mixing: explicit`"));
  // Both the engines and the values they compute.
  EXPECT_THAT(readError(coupledModel(cross(kThrust, kThrust, kThrust, kThrust), "standard",
                                     "control_moment: 2.4e6, ")),
              HasSubstr("flight.roll.control_moment: `flight.engines` gives the roll moment"));
  std::string both = coupledModel(cross(kThrust, kThrust, kThrust, kThrust));
  both.replace(both.find("{gimbal_station: 0.0}"), 21,
               "{gimballed_thrust: 2.0e6, gimbal_station: 0.0}");
  EXPECT_THAT(readError(both), HasSubstr("flight.pitch.propulsion.gimballed_thrust: "
                                         "`flight.engines` gives the thrust and the engines"));
  EXPECT_THAT(readError(coupledModel("    - {name: a, thrust: 1.0e6, y: 1.0, gimbal: both}\n"
                                     "    - {name: a, thrust: 1.0e6, y: -1.0, gimbal: both}\n")),
              HasSubstr("engine `a` is given twice"));
  // Every engine of the pitch command out at the time asked for.
  const FlightModel out = readText(coupledModel(cross(0.0, kThrust, 0.0, kThrust, "pitch", "yaw")));
  try {
    (void)evaluate(*out.find(Plane::kPitch), 0.0);
    ADD_FAILURE() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the pitch command deflects no thrust"));
  }
}

std::string fileText(const std::string& relative) {
  std::ifstream in(lvstab::testing::sourcePath(relative));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Every number of two JSON documents equal to kSameResult (relative, absolute below 1).
void expectSameNumbers(const nlohmann::json& a, const nlohmann::json& b, const std::string& at) {
  ASSERT_EQ(a.type(), b.type()) << at;
  if (a.is_number()) {
    const double x = a.get<double>();
    const double y = b.get<double>();
    EXPECT_NEAR(x, y, kSameResult * std::max(1.0, std::abs(y))) << at;
  } else if (a.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << at;
    for (std::size_t i = 0; i < a.size(); ++i)
      expectSameNumbers(a[i], b[i], at + fmt::format("[{}]", i));
  } else if (a.is_object()) {
    for (auto it = b.begin(); it != b.end(); ++it) {
      ASSERT_TRUE(a.contains(it.key())) << at << "." << it.key();
      expectSameNumbers(a[it.key()], it.value(), at + "." + it.key());
    }
  } else {
    EXPECT_EQ(a, b) << at;
  }
}

void writeText(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

// The shipped example runs; without the engines' masses (whose roll reaction sum m_k l_k r_k
// the directly given form cannot express) it gives the JSON of flight_coupled.yaml without
// its engine, whose T_c and M_r it reproduces, to 1e-9.
TEST(FlightEngines, FourEngineExampleGivesTheCoupledExamplesResults) {
  const auto dir = lvstab::testing::makeTempDir("flight_four_engines");
  const std::string example =
      lvstab::testing::sourcePath("examples/flight_four_engines.yaml").string();
  const lvstab::testing::ProgramRun shipped =
      lvstab::testing::runLvstab({"flight", example, "--json", (dir / "shipped.json").string()});
  ASSERT_EQ(shipped.exit_code, 0) << shipped.err;
  EXPECT_EQ(lvstab::testing::runLvstab({"check", example}).exit_code, 0);
  const std::string masses =
      ",\n       mass: 375.0, cg_from_gimbal: 0.8, inertia_about_gimbal: 625.0}";
  const std::string engines = fileText("examples/flight_four_engines.yaml");
  ASSERT_NE(engines.find(masses), std::string::npos);
  writeText(dir / "engines.yaml", replaceAll(engines, masses, "}"));
  const std::string engine =
      "      engine: {mass: 1500.0, cg_from_gimbal: 0.8, inertia_about_gimbal: 2500.0}\n";
  const std::string coupled = fileText("examples/flight_coupled.yaml");
  ASSERT_NE(coupled.find(engine), std::string::npos);
  writeText(dir / "direct.yaml", replaceAll(coupled, engine, ""));
  const auto a = dir / "engines.json";
  const auto b = dir / "direct.json";
  const lvstab::testing::ProgramRun ra =
      lvstab::testing::runLvstab({"flight", (dir / "engines.yaml").string(), "--json", a.string()});
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  const lvstab::testing::ProgramRun rb =
      lvstab::testing::runLvstab({"flight", (dir / "direct.yaml").string(), "--json", b.string()});
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  std::ifstream ia(a);
  std::ifstream ib(b);
  expectSameNumbers(nlohmann::json::parse(ia), nlohmann::json::parse(ib), "$");
}

}  // namespace
}  // namespace lvstab::flight
