// `lvstab modes`: table, JSON, errors (runs build/lvstab).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lvstab/model/vehicle.h"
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

// The shapes of the default example, read back from the JSON, against the mass and stiffness
// matrices that the library assembles from the same file: Phi^T M Phi = I and
// Phi^T K Phi = diag(omega^2) (to 1e-10 of the scale).
TEST(ModesCommand, ShapesAreMassOrthonormal) {
  const std::filesystem::path dir = testing::makeTempDir("modes-shapes");
  const std::filesystem::path json = dir / "modes.json";
  const std::filesystem::path csv = dir / "shapes.csv";
  const std::filesystem::path example = testing::sourcePath("examples/stage1_60s.yaml");
  const testing::ProgramRun run = testing::runLvstab(
      {"modes", example.string(), "--shapes", "--json", json.string(), "--csv", csv.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("Mode shapes (mass-normalised"));
  std::ifstream in(json);
  const nlohmann::json doc = nlohmann::json::parse(in);
  const model::Vehicle v = model::loadVehicle(example);
  const Eigen::MatrixXd m = Eigen::MatrixXd(v.structure->M());
  const Eigen::MatrixXd k = Eigen::MatrixXd(v.structure->K());
  const Eigen::Index n = m.rows();
  ASSERT_EQ(doc["dof_labels"].size(), static_cast<std::size_t>(n));
  Eigen::MatrixXd phi(n, static_cast<Eigen::Index>(doc["modes"].size()));
  Eigen::VectorXd w2(phi.cols());
  for (Eigen::Index j = 0; j < phi.cols(); ++j) {
    const nlohmann::json& mode = doc["modes"][static_cast<std::size_t>(j)];
    for (Eigen::Index i = 0; i < n; ++i) phi(i, j) = mode["shape"][static_cast<std::size_t>(i)];
    w2(j) = std::pow(mode["omega_rad_s"].get<double>(), 2);
  }
  constexpr double kOrthonormality = 1e-10;
  const Eigen::MatrixXd gm = phi.transpose() * m * phi;
  EXPECT_LT((gm - Eigen::MatrixXd::Identity(phi.cols(), phi.cols())).cwiseAbs().maxCoeff(),
            kOrthonormality);
  const Eigen::MatrixXd gk = phi.transpose() * k * phi;
  EXPECT_LT((gk - Eigen::MatrixXd(w2.asDiagonal())).cwiseAbs().maxCoeff(),
            kOrthonormality * w2.maxCoeff());
  std::ifstream csv_in(csv);
  std::string header;
  std::getline(csv_in, header);
  EXPECT_THAT(header, ::testing::StartsWith("dof,mode_1 [kg^-1/2],mode_2 [kg^-1/2]"));
  // Every shape entry reads back bit for bit as the JSON's (both shortest round-trip).
  for (Eigen::Index i = 0; i < n; ++i) {
    std::string line;
    ASSERT_TRUE(std::getline(csv_in, line));
    std::istringstream cells(line);
    std::string cell;
    std::getline(cells, cell, ',');  // DOF label
    for (Eigen::Index j = 0; j < phi.cols(); ++j) {
      ASSERT_TRUE(std::getline(cells, cell, ','));
      EXPECT_EQ(std::strtod(cell.c_str(), nullptr), phi(i, j)) << cell;
    }
  }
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
  // A valid flight-only vehicle (modes reads the whole vehicle, like every command).
  const std::filesystem::path model =
      testing::sourcePath("examples/flight_slosh_engine_frozen.yaml");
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
