// lvstab sensitivity / dispersion on a model with a flight section (the Greensite vehicle).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

/// The refined margins of the dispersion and the flight analysis' bisected crossings agree
/// to this (relative; the bisection stops at a relative width of its own).
constexpr double kMarginAgreement = 1e-6;

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

std::vector<std::string> csvRow(const std::filesystem::path& p, int row) {
  std::ifstream in(p);
  std::string line;
  for (int k = 0; k <= row; ++k) std::getline(in, line);
  std::vector<std::string> cells;
  std::istringstream s(line);
  for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
  return cells;
}

TEST(FlightDispersionCommand, MarginsPerSampleAreThoseOfTheFlightAnalysisOfItsModel) {
  const auto dir = testing::makeTempDir("flight_dispersion");
  const std::string model = testing::sourcePath("examples/greensite_lv.yaml").string();
  const testing::ProgramRun run = testing::runLvstab(
      {"dispersion", model, "--dispersions",
       testing::sourcePath("tests/uncertainty/greensite_dispersions.yaml").string(), "--time", "60",
       "--samples", "6", "--seed", "5", "--json", (dir / "d.json").string(), "--csv",
       (dir / "d.csv").string(), "--worst", "1", "--worst-dir", (dir / "w").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = readJson(dir / "d.json");
  ASSERT_EQ(j["flight_margins"].size(), 3U);
  for (const auto& m : j["flight_margins"]) {
    EXPECT_LE(m["percentiles"]["p0"].get<double>(), m["percentiles"]["p50"].get<double>());
    EXPECT_LE(m["percentiles"]["p50"].get<double>(), m["percentiles"]["p100"].get<double>());
  }
  // The worst sample's CSV row against `lvstab flight` on the model file of that sample.
  const std::vector<std::string> header = csvRow(dir / "d.csv", 0);
  const std::string file = j["worst"][0]["file"];
  const int sample = j["worst"][0]["sample"];
  const std::vector<std::string> sample_row = csvRow(dir / "d.csv", sample + 1);
  ASSERT_GE(sample_row.size(), header.size() - 1);  // the empty message cell ends the row
  const testing::ProgramRun flight =
      testing::runLvstab({"flight", file, "--time", "60", "--json", (dir / "f.json").string()});
  ASSERT_EQ(flight.exit_code, 0) << flight.err;
  const nlohmann::json f = readJson(dir / "f.json");
  for (std::size_t c = 0; c < header.size(); ++c) {
    for (const char* name : {"rigid_gain_margin_db", "rigid_phase_margin_deg"}) {
      if (header[c].rfind(name, 0) != 0) continue;
      const double expected = f[name].get<double>();
      EXPECT_NEAR(std::stod(sample_row[c]), expected, kMarginAgreement * std::abs(expected))
          << name;
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(FlightSensitivityCommand, WritesTheFlightSectionAndAsksForATime) {
  const auto dir = testing::makeTempDir("flight_sensitivity");
  const std::string model = testing::sourcePath("examples/greensite_lv.yaml").string();
  const testing::ProgramRun run =
      testing::runLvstab({"sensitivity", model, "--time", "60", "--parameter",
                          "flight.actuator.delay", "--json", (dir / "s.json").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = readJson(dir / "s.json");
  ASSERT_TRUE(j.contains("flight"));
  EXPECT_EQ(j["flight"]["parameters"][0]["path"], "flight.actuator.delay");
  ASSERT_FALSE(j["flight"]["poles"].empty());
  for (const auto& m : j["flight"]["margins"]) {
    if (m["name"] == "rigid_phase_margin_deg") {
      // More delay, less phase margin.
      EXPECT_LT(m["d_dp"][0].get<double>(), 0.0);
    }
  }
  const testing::ProgramRun no_time = testing::runLvstab({"sensitivity", model});
  EXPECT_EQ(no_time.exit_code, 1);
  EXPECT_NE(no_time.err.find("--time"), std::string::npos) << no_time.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lvstab
