// `lvstab modes`: table, JSON, errors (runs build/lvstab).
#include <cmath>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

using ::testing::HasSubstr;

TEST(ModesCommand, TableAndJsonForTwoDofChain) {
  const std::filesystem::path dir = testing::makeTempDir("modes-cli");
  const std::filesystem::path model = testing::writeTextFile(
      dir / "v.yaml",
      "name: two masses\n"
      "structure:\n"
      "  nodes: [{id: payload, mass: 3000.0}, {id: stage2_top, mass: 12000.0}]\n"
      "  springs: [{between: [payload, stage2_top], stiffness: 1.5e8}]\n");
  const std::filesystem::path json = dir / "modes.json";
  const testing::ProgramRun run =
      testing::runLvstab({"modes", model.string(), "--json", json.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("frequency (Hz)"));
  EXPECT_THAT(run.out, HasSubstr("rigid"));
  EXPECT_THAT(run.out, HasSubstr("elastic"));
  std::ifstream in(json);
  const nlohmann::json doc = nlohmann::json::parse(in);
  ASSERT_EQ(doc["modes"].size(), 2u);
  EXPECT_TRUE(doc["modes"][0]["rigid"].get<bool>());
  EXPECT_DOUBLE_EQ(doc["modes"][0]["frequency_hz"].get<double>(), 0.0);
  const double f = std::sqrt(1.5e8 * (1.0 / 3000.0 + 1.0 / 12000.0)) / (2.0 * M_PI);
  EXPECT_NEAR(doc["modes"][1]["frequency_hz"].get<double>(), f, 1e-10 * f);
  EXPECT_NEAR(doc["modes"][0]["generalized_mass"].get<double>(), 15000.0, 1e-8);
  EXPECT_FALSE(doc["modes"][1]["rigid"].get<bool>());
}

TEST(ModesCommand, FmaxKeepsModesBelowCutoff) {
  const testing::ProgramRun run = testing::runLvstab(
      {"modes", testing::testDataPath("structure/small_vehicle.yaml").string(), "--fmax", "36"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("2 modes <= 36 Hz (1 rigid, 1 elastic)"));
}

TEST(ModesCommand, BadModelExitsOneAndWritesNothing) {
  const std::filesystem::path dir = testing::makeTempDir("modes-cli-bad");
  const std::filesystem::path json = dir / "modes.json";
  const std::filesystem::path model = testing::testDataPath("structure/bad/unknown_node.yaml");
  const testing::ProgramRun run =
      testing::runLvstab({"modes", model.string(), "--json", json.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("lvstab: error: "));
  EXPECT_THAT(run.err, HasSubstr("structure.springs[3].between[1]: unknown node 'pmup'"));
  EXPECT_FALSE(std::filesystem::exists(json));
}

TEST(ModesCommand, ModelWithoutStructure) {
  const std::filesystem::path dir = testing::makeTempDir("modes-cli-nostruct");
  const std::filesystem::path model = testing::writeTextFile(dir / "v.yaml", "flight: {}\n");
  const testing::ProgramRun run = testing::runLvstab({"modes", model.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("no 'structure' section"));
}

TEST(ModesCommand, BadFmaxIsAUsageError) {
  const testing::ProgramRun run = testing::runLvstab(
      {"modes", testing::testDataPath("structure/small_vehicle.yaml").string(), "--fmax", "-3"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("--fmax"));
}

TEST(ModesCommand, UnwritableJsonIsAnInputError) {
  const testing::ProgramRun run =
      testing::runLvstab({"modes", testing::testDataPath("structure/small_vehicle.yaml").string(),
                          "--json", "/nonexistent-dir/lvstab/modes.json"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("lvstab: error: "));
}

}  // namespace
}  // namespace lvstab
