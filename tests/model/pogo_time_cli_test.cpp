// lvstab pogo MODEL --time T: the scheduled model's frozen vehicle at T, analysed as one.
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "test_support.h"

namespace lvstab::model {
namespace {

using ::testing::HasSubstr;
using testing::runLvstab;
using testing::sourcePath;

/// Band roots of the CLI and of the library on the same vehicle: the same computation, only
/// the JSON's decimal rendering between them.
constexpr double kSameComputation = 1e-10;

const std::string kExample = "examples/stage1_pogo_sweep.yaml";

TEST(PogoTimeCli, OneTimeIsTheAnalysisOfTheInterpolatedVehicle) {
  const auto json_path = testing::makeTempDir("pogo_time") / "out.json";
  const auto run = runLvstab(
      {"pogo", sourcePath(kExample).string(), "--time", "40", "--json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream in(json_path);
  const nlohmann::json j = nlohmann::json::parse(in);
  const ScheduledVehicle sv = ScheduledVehicle::load(sourcePath(kExample));
  const pogo::VehicleAnalysis a = pogo::analyze(sv.at(40.0));
  std::vector<Complex> cli;
  for (const auto& e : j["eigenvalues"]) {
    if (e["in_band"].get<bool>()) {
      cli.emplace_back(e["real"].get<double>(), e["imag"].get<double>());
    }
  }
  std::vector<Complex> lib;
  for (const pogo::Root& r : a.result.roots) {
    if (r.kind == pogo::RootKind::kBand) lib.push_back(r.s);
  }
  ASSERT_EQ(cli.size(), lib.size());
  ASSERT_FALSE(lib.empty());
  for (std::size_t i = 0; i < lib.size(); ++i) {
    EXPECT_TRUE(testing::relativelyNear(cli[i], lib[i], kSameComputation)) << i;
  }
}

TEST(PogoTimeCli, TimeOutsideTheTablesIsAnInputError) {
  const auto run = runLvstab({"pogo", sourcePath(kExample).string(), "--time", "200"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("flight time 200 s is outside the model's tables [0, 150] s"));
}

TEST(PogoTimeCli, ScheduledModelWithoutATimeAsksForOne) {
  const auto run = runLvstab({"pogo", sourcePath(kExample).string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("structure.nodes[3].mass"));
  EXPECT_THAT(run.err, HasSubstr("--time T"));
}

TEST(PogoTimeCli, CheckValidatesAScheduledModelAtEveryKnot) {
  const auto run = runLvstab({"check", sourcePath(kExample).string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Tables: two node masses, a_x, h_T, p_u; knots 0, 50, 100, 150 s (those of a_x).
  EXPECT_THAT(run.out, HasSubstr("schedule: 5 table(s) over time in structure/propulsion/pogo, "
                                 "0-150 s, checked at each of the 4 knot times"));
}

TEST(PogoTimeCli, PlainModelAtAnyTimeIsThePlainAnalysis) {
  const auto timed =
      runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string(), "--time", "60"});
  const auto plain = runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string()});
  ASSERT_EQ(timed.exit_code, 0) << timed.err;
  // The tables of the two outputs are the same (only the timing line differs).
  const auto table = [](const std::string& out) { return out.substr(0, out.find("time:")); };
  EXPECT_EQ(table(timed.out), table(plain.out));
}

}  // namespace
}  // namespace lvstab::model
