// The flight writers of `lvstab flight --time T` (report::frequencyResponseCsv,
// coupledFrequencyCsv, planeAtTimeJson): checked against values set by hand (a loop value
// L = -1 + j is 20 log10 sqrt(2) dB at 135 deg) and against the time responses themselves.
#include <cmath>
#include <complex>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lvstab/model/analyses.h"
#include "lvstab/model/flight_analyses.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/report/flight_csv.h"
#include "lvstab/report/flight_json.h"
#include "test_support.h"

namespace lvstab::report {
namespace {

/// Shortest round-trip numbers: a value read back is within a few ulps.
constexpr double kReadBack = 1e-14;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<double> numbers(const std::string& line, std::size_t skip) {
  std::vector<double> out;
  std::istringstream in(line);
  std::string cell;
  for (std::size_t k = 0; std::getline(in, cell, ','); ++k) {
    if (k >= skip) out.push_back(std::stod(cell));
  }
  return out;
}

flight::LoopAnalysis handMadeLoop() {
  flight::LoopAnalysis r;
  r.frequency_response = {{2.0, {-1.0, 1.0}}, {5.0, {0.5, 0.0}}};
  return r;
}

TEST(FlightWriters, TheFrequencyCsvHasGainAndPhaseOfEachPoint) {
  const std::vector<std::string> rows = lines(frequencyResponseCsv(handMadeLoop()));
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_NE(rows[0].find("omega [rad/s]"), std::string::npos) << rows[0];
  EXPECT_NE(rows[0].find("phase [deg]"), std::string::npos) << rows[0];
  const std::vector<double> first = numbers(rows[1], 0);
  ASSERT_EQ(first.size(), 5U);
  EXPECT_EQ(first[0], 2.0);
  EXPECT_NEAR(first[3], 10.0 * std::log10(2.0), kReadBack);
  EXPECT_NEAR(first[4], 135.0, 135.0 * kReadBack);
  const std::vector<double> second = numbers(rows[2], 0);
  EXPECT_NEAR(second[3], 20.0 * std::log10(0.5), kReadBack);
  EXPECT_EQ(second[4], 0.0);
}

TEST(FlightWriters, TheCoupledFrequencyCsvNamesTheLoopOfEachRow) {
  flight::CoupledAnalysis r;
  r.loops.push_back({flight::Channel::kPitch, handMadeLoop()});
  r.loops.push_back({flight::Channel::kRoll, handMadeLoop()});
  const std::vector<std::string> rows = lines(coupledFrequencyCsv(r));
  ASSERT_EQ(rows.size(), 5U);
  EXPECT_EQ(rows[0].rfind("loop", 0), 0U) << rows[0];
  EXPECT_EQ(rows[1].rfind("pitch,", 0), 0U) << rows[1];
  EXPECT_EQ(rows[4].rfind("roll,", 0), 0U) << rows[4];
  EXPECT_NEAR(numbers(rows[3], 1)[3], 10.0 * std::log10(2.0), kReadBack);
}

TEST(FlightWriters, TheJsonCarriesThePeaksOfTheResponsesSimulated) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  flight::ResponseOptions ropt;
  ropt.duration_s = 1.0;
  // At lift-off (velocity 0) the wind inputs are skipped: absent from the JSON.
  const model::PlaneAtTime at = model::flightAtTime(model::flightPlane(v, ""), 0.0, {}, ropt);
  const nlohmann::json j = planeAtTimeJson(at);
  EXPECT_EQ(j["time_responses_autopilot"], "continuous");
  const nlohmann::json& responses = j["time_responses"];
  ASSERT_EQ(responses.size(), 1U) << responses.dump();
  const flight::TimeResponse& step = *at.responses[0].response;
  const nlohmann::json& s = responses[flight::responseInputName(step.input)];
  EXPECT_EQ(s["theta_peak_rad"].get<double>(), step.peak("theta_rad"));
  EXPECT_EQ(s["q_alpha_peak_pa_rad"].get<double>(), step.peak("q_alpha_pa_rad"));
  EXPECT_EQ(s["diverged"].get<bool>(), step.diverged);
  EXPECT_EQ(j["time_s"], loopAnalysisJson(at.analysis)["time_s"]);
}

}  // namespace
}  // namespace lvstab::report
