// lvstab dispersion --margins band: the margins of a sample against an independent route,
// `lvstab pogo --margins band --json` on the sample's own model file (--worst).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

/// The sample's margins and those of `lvstab pogo` on its written model: the same problem
/// with roots converged from other starts (Newton to ~1e-14), so this relative agreement.
constexpr double kMarginAgreement = 1e-9;

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

/// The band root of `lvstab pogo --json` nearest in frequency to f_hz.
const nlohmann::json& nearestBandRoot(const nlohmann::json& pogo, double f_hz) {
  const nlohmann::json* best = nullptr;
  double distance = std::numeric_limits<double>::infinity();
  for (const nlohmann::json& e : pogo["eigenvalues"]) {
    if (!e["in_band"].get<bool>()) continue;
    const double d = std::abs(e["frequency_hz"].get<double>() - f_hz);
    if (d < distance) {
      distance = d;
      best = &e;
    }
  }
  return *best;
}

/// One margin of the dispersion's sample against `lvstab pogo`'s of the same root.
void expectSameMargin(const nlohmann::json& sample, const nlohmann::json& pogo,
                      const std::string& value_name, const std::string& where) {
  if (pogo["found"].get<bool>()) {
    ASSERT_FALSE(sample["value"].is_null()) << where << ": " << sample.dump();
    const double expected = pogo[value_name].get<double>();
    EXPECT_NEAR(sample["value"].get<double>(), expected, kMarginAgreement * std::abs(expected))
        << where;
  } else {
    EXPECT_TRUE(sample["value"].is_null()) << where;
    EXPECT_EQ(sample["reason"], pogo["beyond_limit"].get<bool>() ? "beyond" : "not_converged")
        << where;
  }
}

TEST(DispersionMarginsCommand, SampleMarginsEqualThoseOfLvstabPogoOnTheSamplesModelFile) {
  const auto dir = testing::makeTempDir("dispersion_margins");
  const testing::ProgramRun run = testing::runLvstab(
      {"dispersion", testing::sourcePath("examples/stage1_60s.yaml").string(), "--dispersions",
       testing::sourcePath("examples/stage1_60s_dispersions.yaml").string(), "--samples", "6",
       "--seed", "11", "--margins", "band", "--json", (dir / "d.json").string(), "--worst", "2",
       "--worst-dir", (dir / "w").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json d = readJson(dir / "d.json");
  ASSERT_EQ(d["margins"], "band");
  ASSERT_EQ(d["worst"].size(), 2U);
  int found = 0;
  for (const nlohmann::json& w : d["worst"]) {
    const long sample = w["sample"].get<long>();
    const std::string pogo_json = (dir / ("p" + std::to_string(sample) + ".json")).string();
    const testing::ProgramRun pogo = testing::runLvstab(
        {"pogo", w["file"].get<std::string>(), "--margins", "band", "--json", pogo_json});
    ASSERT_EQ(pogo.exit_code, 0) << pogo.err;
    const nlohmann::json p = readJson(pogo_json);
    const nlohmann::json& roots = d["sample_margins"][static_cast<std::size_t>(sample)]["roots"];
    ASSERT_EQ(roots.size(), d["roots"].size());
    for (std::size_t k = 0; k < roots.size(); ++k) {
      const double f0 = d["roots"][k]["nominal_frequency_hz"].get<double>();
      const nlohmann::json& m = nearestBandRoot(p, f0)["margins"];
      ASSERT_FALSE(m.is_null());
      const std::string where = "sample " + std::to_string(sample) + " root " + std::to_string(k);
      expectSameMargin(roots[k]["gain"], m["gain"], "gain", where + " gain");
      expectSameMargin(roots[k]["phase_rad"], m["phase"], "phase_rad", where + " phase");
      expectSameMargin(roots[k]["damping_factor"], m["damping"], "damping_factor",
                       where + " damping");
      for (const char* name : {"gain", "phase", "damping"}) found += m[name]["found"].get<bool>();
    }
  }
  EXPECT_GT(found, 0);  // some margins are found values, not only reasons
  std::filesystem::remove_all(dir);
}

TEST(DispersionMarginsCommand, MarginsAllIsRefusedWithTheChoices) {
  const testing::ProgramRun run = testing::runLvstab(
      {"dispersion", testing::sourcePath("examples/stage1_60s.yaml").string(), "--dispersions",
       testing::sourcePath("examples/stage1_60s_dispersions.yaml").string(), "--samples", "2",
       "--margins", "all"});
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_NE(run.err.find("--margins"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace lvstab
