#include <fstream>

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
  EXPECT_TRUE(std::filesystem::exists(dir / "resp_attitude_step.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "resp_gust.csv"));
  std::ifstream csv(dir / "resp_shear.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("time_s,theta_rad"));
  EXPECT_THAT(header, HasSubstr("q_alpha_pa_rad"));
  EXPECT_THAT(header, HasSubstr("q_first"));
}

TEST(FlightCli, SweepReportsStabilityAtEveryTime) {
  const auto dir = testing::makeTempDir("flight_sweep");
  const auto json_path = dir / "sweep.json";
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/greensite_lv.yaml").string(), "--sweep",
                 "0:25:150", "--json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("closed loop stable at every time: yes"));
  const nlohmann::json j = readJson(json_path);
  EXPECT_EQ(j["sweep"].size(), 7u);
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
  EXPECT_THAT(run.err, HasSubstr("bad.yaml:10:"));
  EXPECT_THAT(run.err, HasSubstr("flight.vehicle.inertia"));
  EXPECT_FALSE(std::filesystem::exists(json_path));
}

TEST(FlightCli, BadSweepIsAnInputError) {
  const testing::ProgramRun run = runLvstab(
      {"flight", sourcePath("examples/greensite_lv.yaml").string(), "--sweep", "0:0:10"});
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
