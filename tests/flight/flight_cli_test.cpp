#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

using ::testing::HasSubstr;
using testing::runLvstab;
using testing::sourcePath;

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(FlightCli, FrozenTimeAnalysisWritesJson) {
  const auto dir = testing::makeTempDir("flight_cli");
  const auto json_path = dir / "out.json";
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv.yaml").string(), "--time", "50",
                 "--json", json_path.string(), "--csv", (dir / "resp").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("open-loop (airframe) poles"));
  EXPECT_THAT(run.out, HasSubstr("rigid_phase"));
  EXPECT_THAT(run.out, HasSubstr("[PASS] closed loop stable"));
  const nlohmann::json j = readJson(json_path);
  EXPECT_EQ(j["open_loop_poles"].size(), 6u);
  EXPECT_TRUE(j["closed_loop_stable"].get<bool>());
  ASSERT_FALSE(j["margins"].empty());
  for (const auto& m : j["margins"]) {
    EXPECT_TRUE(m.contains("kind") && m.contains("frequency_rad_s") && m.contains("gain_db") &&
                m.contains("phase_deg"));
  }
  ASSERT_TRUE(j.contains("rigid_lower_gain_margin_db") && j.contains("rigid_upper_gain_margin_db"));
  EXPECT_LT(j["rigid_lower_gain_margin_db"].get<double>(), 0.0);
  EXPECT_GT(j["rigid_upper_gain_margin_db"].get<double>(), 0.0);
  EXPECT_GT(j["nyquist_distance"]["value"].get<double>(), 0.0);
  EXPECT_GT(j["disk_margin"]["alpha"].get<double>(), 0.0);
  EXPECT_TRUE(j["disk_margin"].contains("gain_high_db") && j["disk_margin"].contains("phase_deg"));
  bool delay_kind = false;
  for (const auto& m : j["margins"]) delay_kind = delay_kind || m["kind"] == "delay";
  EXPECT_TRUE(delay_kind);
  EXPECT_THAT(run.out, HasSubstr("Nyquist distance min|1 + L|"));
  EXPECT_TRUE(std::filesystem::exists(dir / "resp_attitude_step.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "resp_gust.csv"));
  std::ifstream csv(dir / "resp_shear.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("time [s],theta [rad]"));
  EXPECT_THAT(header, HasSubstr("q_alpha [Pa rad]"));
  EXPECT_THAT(header, HasSubstr("q_first [m]"));
}

TEST(FlightCli, SweepReportsStabilityAtEveryTime) {
  const auto dir = testing::makeTempDir("flight_sweep");
  const auto json_path = dir / "sweep.json";
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv.yaml").string(), "--sweep", "0:25:150",
                 "--json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("closed loop stable at every time: yes"));
  const nlohmann::json j = readJson(json_path);
  EXPECT_EQ(j["sweep"].size(), 7u);
  EXPECT_THAT(run.out, HasSubstr("GM lower (dB)"));
  EXPECT_THAT(run.out, HasSubstr("min|1+L|"));
  for (const auto& row : j["sweep"]) {
    EXPECT_TRUE(row.contains("nyquist_distance") && row.contains("disk_margin"));
  }
  EXPECT_TRUE(j["all_closed_loop_stable"].get<bool>());
}

TEST(FlightCli, TablesNeedATime) {
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv.yaml").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("give --time T or --sweep"));
}

TEST(FlightCli, TimeOutsideTablesIsAnInputError) {
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv.yaml").string(), "--time", "200"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("flight.coefficients"));
  EXPECT_THAT(run.err, HasSubstr("outside the table [0, 150] s"));
}

TEST(FlightCli, BadModelReportsFieldPathAndWritesNoJson) {
  const auto dir = testing::makeTempDir("flight_bad");
  std::ifstream in(sourcePath("examples/flight_slosh_engine.yaml"));
  std::string text;
  for (std::string line; std::getline(in, line);) text += line + "\n";
  text.replace(text.find("inertia: 5.0e6"), 14, "inertia: -5.0e6");
  const auto model = testing::writeTextFile(dir / "bad.yaml", text);
  const auto json_path = dir / "out.json";
  const testing::ProgramRun run =
      runLvstab({"flight", model.string(), "--json", json_path.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("bad.yaml:11:"));
  EXPECT_THAT(run.err, HasSubstr("flight.vehicle.inertia"));
  EXPECT_FALSE(std::filesystem::exists(json_path));
}

TEST(FlightCli, YawPlaneIsAnalysedOnRequest) {
  const auto dir = testing::makeTempDir("flight_yaw");
  const std::string plane =
      "    form: coefficients\n"
      "    coefficients: {velocity: 400, mu_alpha: MU, mu_c: 4.0, a1: -0.01, a3: 10, a4: -12,\n"
      "                   gimballed_thrust: 1.0e6}\n"
      "    actuator: {omega: 60.0, damping: 0.7, delay: 0.01}\n"
      "    autopilot: {k_theta: 1.0, k_theta_dot: 0.3}\n";
  std::string pitch = plane, yaw = plane;
  pitch.replace(pitch.find("MU"), 2, "1.0");
  yaw.replace(yaw.find("MU"), 2, "2.25");
  const auto model =
      testing::writeTextFile(dir / "two.yaml", "flight:\n  pitch:\n" + pitch + "  yaw:\n" + yaw);
  const auto json_path = dir / "yaw.json";
  const testing::ProgramRun run =
      runLvstab({"flight", model.string(), "--plane", "yaw", "--json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("yaw plane"));
  const nlohmann::json j = readJson(json_path);
  EXPECT_EQ(j["plane"], "yaw");
  // The yaw data has mu_alpha = 2.25: an aerodynamic pole near +1.5 (z coupling is weak).
  bool found = false;
  for (const auto& p : j["open_loop_poles"]) {
    found = found || std::abs(p[0].get<double>() - 1.5) < 0.05;
  }
  EXPECT_TRUE(found);
  const auto pitch_only = testing::writeTextFile(dir / "pitch.yaml", "flight:\n  pitch:\n" + pitch);
  const testing::ProgramRun missing = runLvstab({"flight", pitch_only.string(), "--plane", "yaw"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_THAT(missing.err, HasSubstr("no yaw plane"));
}

TEST(FlightCli, FrequencyCsvAndDuration) {
  const auto dir = testing::makeTempDir("flight_freq");
  const auto freq = dir / "L.csv";
  const testing::ProgramRun run = runLvstab(
      {"flight", sourcePath("examples/flight_slosh_engine.yaml").string(), "--frequency-csv",
       freq.string(), "--duration", "2", "--csv", (dir / "r").string(), "--points", "400"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("time responses (2.00 s)"));
  std::ifstream in(freq);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "omega [rad/s],L_re [1],L_im [1],gain [dB],phase [deg]");
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_GE(lines, 400);
  std::ifstream step(dir / "r_attitude_step.csv");
  int samples = -1;  // header
  for (std::string line; std::getline(step, line);) ++samples;
  EXPECT_EQ(samples, 2001);  // 2 s at 1 ms, both ends
}

TEST(FlightCli, BadSweepIsAnInputError) {
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv.yaml").string(), "--sweep", "0:0:10"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("--sweep"));
}

TEST(FlightCli, SloshEngineExampleShowsTailWagsDog) {
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/flight_slosh_engine.yaml").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("tail-wags-dog zero omega_TWD = 38.85"));
  EXPECT_THAT(run.out, HasSubstr("slosh        lox"));
}

}  // namespace
}  // namespace lvstab

namespace lvstab {
namespace {

// The slosh modes of the example cost rigid-body margin compared with frozen propellant.
TEST(FlightCli, SloshReducesTheRigidMarginsOfTheExample) {
  const auto dir = testing::makeTempDir("flight_slosh");
  const auto with = dir / "with.json";
  const auto without = dir / "without.json";
  ASSERT_EQ(runLvstab({"flight", sourcePath("examples/flight_slosh_engine.yaml").string(), "--json",
                       with.string()})
                .exit_code,
            0);
  ASSERT_EQ(runLvstab({"flight", sourcePath("examples/flight_slosh_engine_frozen.yaml").string(),
                       "--json", without.string()})
                .exit_code,
            0);
  const nlohmann::json a = readJson(with);
  const nlohmann::json b = readJson(without);
  EXPECT_LT(a["rigid_phase_margin_deg"].get<double>(), b["rigid_phase_margin_deg"].get<double>());
  EXPECT_LT(a["rigid_gain_margin_db"].get<double>(), b["rigid_gain_margin_db"].get<double>());
  EXPECT_LT(a["delay_margin_s"].get<double>(), b["delay_margin_s"].get<double>());
  int slosh = 0;
  for (const auto& m : a["margins"]) slosh += m["kind"] == "slosh" ? 1 : 0;
  EXPECT_GE(slosh, 1);
  for (const auto& m : b["margins"]) EXPECT_NE(m["kind"], "slosh");
  EXPECT_EQ(a["open_loop_poles"].size(), 10u);  // 5 coordinates, 2 states each
}

TEST(FlightCli, TinyVelocityIsIllConditionedNotAHang) {
  // aero.velocity 1e-300 (allowed as implausible): the rates over velocity reach 1e301 1/s.
  std::ifstream in(sourcePath("examples/flight_slosh_engine.yaml"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string from = "velocity: 420.0";
  text.replace(text.find(from), from.size(), "velocity: 1e-300");
  const auto model = testing::writeTextFile(testing::makeTempDir("flight_tiny_velocity") / "v.yaml",
                                            "allow_implausible: true\n" + text);
  const auto run = runLvstab({"flight", model.string(), "--time", "0"});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_THAT(run.err,
              HasSubstr("ill-conditioned at t = 0 s: the model's scales span 301 decades"));
  EXPECT_THAT(run.err, HasSubstr("flight.aero.velocity"));
}

}  // namespace
}  // namespace lvstab

namespace lvstab {
namespace {

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(FlightCliSampledData, DigitalGreensiteShowsTheSampledLoopInTextAndJson) {
  const auto dir = testing::makeTempDir("flight_digital");
  const auto json_path = dir / "out.json";
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv_digital.yaml").string(), "--time",
                 "70", "--json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("sampled-data autopilot: T = 0.01 s"));
  EXPECT_THAT(run.out, HasSubstr("discrete closed-loop eigenvalues z"));
  EXPECT_THAT(run.out, HasSubstr("exact sampled-data response"));
  EXPECT_THAT(run.out, HasSubstr("[PASS] closed loop stable"));
  EXPECT_THAT(run.out, HasSubstr("continuous autopilot: the sampled-data loop is analysed"));
  // Strict JSON: parses, no NaN (nlohmann writes null for it), the sampled block complete.
  const std::string text = readText(json_path);
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_DOUBLE_EQ(j["sample_time_s"].get<double>(), 0.01);
  const nlohmann::json& sd = j["sampled_data"];
  EXPECT_EQ(sd["delay_samples"].get<int>(), 3);  // 1 computation + 0.02 s / 0.01 s
  EXPECT_FALSE(sd["closed_loop_eigenvalues_delay_as_pade"].get<bool>());
  EXPECT_EQ(j["time_responses_autopilot"], "continuous");
  const double radius = sd["closed_loop_spectral_radius"].get<double>();
  EXPECT_LT(radius, 1.0);
  double largest = 0.0;
  for (const auto& z : sd["closed_loop_poles_z"]) {
    const double re = z["re"].get<double>();
    const double im = z["im"].get<double>();
    EXPECT_NEAR(z["magnitude"].get<double>(), std::hypot(re, im), 1e-15);
    largest = std::max(largest, std::hypot(re, im));
  }
  EXPECT_DOUBLE_EQ(largest, radius);
  for (const char* key :
       {"rigid_gain_margin_db", "rigid_phase_margin_deg", "rigid_lower_gain_margin_db",
        "rigid_upper_gain_margin_db", "delay_margin_s"}) {
    EXPECT_TRUE(j[key].is_number()) << key;
  }
  EXPECT_GT(j["nyquist_distance"]["value"].get<double>(), 0.0);
  EXPECT_GT(j["disk_margin"]["alpha"].get<double>(), 0.0);
  // The hold and the computation delay cost phase: below the continuous autopilot's margin.
  const auto cont_path = dir / "continuous.json";
  ASSERT_EQ(runLvstab({"flight", sourcePath("examples/greensite_lv.yaml").string(), "--time", "70",
                       "--json", cont_path.string()})
                .exit_code,
            0);
  const nlohmann::json jc = readJson(cont_path);
  EXPECT_EQ(jc["sample_time_s"].get<double>(), 0.0);
  EXPECT_FALSE(jc.contains("sampled_data"));
  EXPECT_LT(j["rigid_phase_margin_deg"].get<double>(), jc["rigid_phase_margin_deg"].get<double>());
}

TEST(FlightCliSampledData, SweepHasTheSampleTimeAndSpectralRadius) {
  const auto dir = testing::makeTempDir("flight_digital_sweep");
  const auto json_path = dir / "sweep.json";
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv_digital.yaml").string(), "--sweep",
                 "0:50:150", "--json", json_path.string(), "--csv", (dir / "s").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("max|z|"));
  EXPECT_THAT(run.out, HasSubstr("closed loop stable at every time: yes"));
  const nlohmann::json j = readJson(json_path);
  ASSERT_EQ(j["sweep"].size(), 4u);
  for (const auto& row : j["sweep"]) {
    EXPECT_LT(row["sampled_data"]["closed_loop_spectral_radius"].get<double>(), 1.0);
  }
  std::ifstream csv(dir / "s_sweep.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("sample_time [s],closed_loop_spectral_radius [1]"));
}

/// The digital example with `from` replaced by `to` (the first occurrence).
std::filesystem::path digitalVariant(const std::filesystem::path& dir, const std::string& from,
                                     const std::string& to) {
  std::string text = readText(sourcePath("examples/greensite_lv_digital.yaml"));
  text.replace(text.find(from), from.size(), to);
  return testing::writeTextFile(dir / "bad.yaml", text);
}

TEST(FlightCliSampledData, BadSampledDataKeysNameTheFieldAndExit1) {
  const auto dir = testing::makeTempDir("flight_digital_bad");
  struct Case {
    std::string from, to, field, expected;
  };
  const std::vector<Case> cases = {
      {"sample_time: 0.01", "sample_time: -0.01", "flight.autopilot.sample_time",
       "expected a non-negative number"},
      {"sample_time: 0.01", "sample_time: 20", "flight.autopilot.sample_time", "[0, 10]"},
      {"computation_delay_samples: 1", "computation_delay_samples: 1.5",
       "flight.autopilot.computation_delay_samples", "integer"},
      {"sample_time: 0.01  # 100 Hz flight computer", "sample_time: 0",
       "flight.autopilot.computation_delay_samples", "needs autopilot.sample_time > 0"},
      {"computation_delay_samples: 1",
       "computation_delay_samples: 1\n    digital_filter:\n"
       "      - {numerator: [1, 0.5], denominator: [1, -1.9, 0.8]}",
       "flight.autopilot.digital_filter[0].denominator", "unit circle"},
      {"computation_delay_samples: 1",
       "computation_delay_samples: 1\n    digital_filter:\n"
       "      - {numerator: [1, 0.5, 0.1, 0.2], denominator: [1]}",
       "flight.autopilot.digital_filter[0].numerator", "1 to 3"},
      {"computation_delay_samples: 1", "computation_delay_samples: 1\n    sample_rate: 100",
       "sample_rate", "sample_time"},
  };
  for (const Case& c : cases) {
    const auto model = digitalVariant(dir, c.from, c.to);
    const testing::ProgramRun run = runLvstab({"flight", model.string(), "--time", "70"});
    EXPECT_EQ(run.exit_code, 1) << c.to;
    EXPECT_THAT(run.err, HasSubstr("bad.yaml:")) << c.to;
    EXPECT_THAT(run.err, HasSubstr(c.field)) << c.to << "\n" << run.err;
    EXPECT_THAT(run.err, HasSubstr(c.expected)) << c.to << "\n" << run.err;
    const testing::ProgramRun check = runLvstab({"check", model.string()});
    EXPECT_EQ(check.exit_code, 1) << c.to << "\n" << check.out << check.err;
  }
}

TEST(FlightCliSampledData, ADigitalSectionIsAcceptedAndCheckPasses) {
  const auto dir = testing::makeTempDir("flight_digital_section");
  // A unity-DC-gain first-order low pass at 100 Hz sampling: (0.2 + 0.2 z^-1)/(1 - 0.6 z^-1).
  const auto model = digitalVariant(dir, "computation_delay_samples: 1",
                                    "computation_delay_samples: 1\n    digital_filter:\n"
                                    "      - {numerator: [0.2, 0.2], denominator: [1, -0.6]}");
  const testing::ProgramRun run = runLvstab({"flight", model.string(), "--time", "70"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("filter_2_1"));  // the Tustin bending filter, then this one
  const testing::ProgramRun check = runLvstab({"check", model.string()});
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

}  // namespace
}  // namespace lvstab
