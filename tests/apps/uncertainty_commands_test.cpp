// lvstab sensitivity / lvstab dispersion on the command line.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

using testing::runLvstab;

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

TEST(SensitivityCommand, WritesJsonAndNamesAnUnknownPath) {
  const auto dir = testing::makeTempDir("sensitivity");
  const std::string model = testing::sourcePath("examples/stage1_60s.yaml").string();
  const testing::ProgramRun run =
      runLvstab({"sensitivity", model, "--parameter", "structure.damping.modal", "--json",
                 (dir / "s.json").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = readJson(dir / "s.json");
  ASSERT_FALSE(j["roots"].empty());
  for (const auto& root : j["roots"]) {
    // More structural damping never lowers a root's damping ratio here (the sign of the
    // physics), and p dzeta/dp is p times dzeta/dp.
    const auto& p = root["parameters"][0];
    EXPECT_EQ(p["path"], "structure.damping.modal");
    EXPECT_DOUBLE_EQ(p["normalized_zeta"].get<double>(),
                     p["value"].get<double>() * p["dzeta_dp"].get<double>());
  }
  const testing::ProgramRun bad =
      runLvstab({"sensitivity", model, "--parameter", "structure.nodes[99].mass"});
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("structure.nodes[99].mass"), std::string::npos) << bad.err;
  std::filesystem::remove_all(dir);
}

TEST(DispersionCommand, WorstSamplesAreModelsThatReproduceThem) {
  const auto dir = testing::makeTempDir("dispersion");
  const std::string model = testing::sourcePath("examples/stage1_60s.yaml").string();
  const testing::ProgramRun run = runLvstab(
      {"dispersion", model, "--dispersions",
       testing::sourcePath("examples/stage1_60s_dispersions.yaml").string(), "--samples", "16",
       "--seed", "3", "--json", (dir / "d.json").string(), "--csv", (dir / "d.csv").string(),
       "--worst", "1", "--worst-dir", (dir / "worst").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = readJson(dir / "d.json");
  EXPECT_EQ(j["samples"], 16);
  const double lo = j["clopper_pearson_95"][0], hi = j["clopper_pearson_95"][1];
  EXPECT_LE(lo, j["probability_growing"].get<double>());
  EXPECT_GE(hi, j["probability_growing"].get<double>());
  const std::string worst = j["worst"][0]["file"];
  const testing::ProgramRun again = runLvstab({"pogo", worst, "--json", (dir / "p.json").string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  // The model file reproduces the sample: the same least damping ratio over the band roots
  // (the values are written with the shortest text that reads back to the same doubles), to
  // the Newton tolerance (the sample is warm-started from the nominal, `lvstab pogo` is not).
  constexpr double kNewtonShare = 1e-9;
  double least = 1e300;
  const nlohmann::json pogo = readJson(dir / "p.json");
  for (const auto& root : pogo["eigenvalues"]) {
    if (root["kind"] == "band") least = std::min(least, root["damping_ratio"].get<double>());
  }
  EXPECT_NEAR(least, j["worst"][0]["min_damping_ratio"].get<double>(), kNewtonShare * least);
  std::ifstream csv(dir / "d.csv");
  std::string line;
  long rows = 0;
  while (std::getline(csv, line)) {
    if (rows++ > 0) continue;
    // Header cells `name [unit]` (text columns bare): sample, status, growing [1],
    // min_damping_ratio [1], each parameter by field path with its unit, root_k_* per root.
    const std::regex cell(R"(^(\S+)( \[([^\[\],"]+)\])?$)");
    std::istringstream cells(line);
    std::vector<std::string> header;
    for (std::string c; std::getline(cells, c, ',');) {
      EXPECT_TRUE(std::regex_match(c, cell)) << "'" << c << "'";
      header.push_back(c);
    }
    ASSERT_GE(header.size(), 6U);
    EXPECT_EQ(header[0], "sample");
    EXPECT_EQ(header[2], "growing [1]");
    EXPECT_EQ(header[3], "min_damping_ratio [1]");
    EXPECT_EQ(header.back(), "message");
    EXPECT_NE(line.find("root_1_frequency [Hz],root_1_damping_ratio [1]"), std::string::npos)
        << line;
  }
  EXPECT_EQ(rows, 17);  // header + every sample
  // Without a dispersions section: an input error saying so.
  const testing::ProgramRun none = runLvstab({"dispersion", model, "--samples", "4"});
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.err.find("dispersions"), std::string::npos) << none.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lvstab
