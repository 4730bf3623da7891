// `lvstab impedance` through the built program.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lvstab/core/numeric.h"
#include "lvstab/io/csv.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/propulsion/reader.h"
#include "test_support.h"

namespace lvstab::propulsion {
namespace {

using ::testing::HasSubstr;
using testing::runLvstab;

std::string example() { return testing::testDataPath("propulsion/lox_four_engines.yaml").string(); }

FeedSystem exampleSystem() {
  const std::unique_ptr<io::Document> doc = model::openVehicleFile(example());
  std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nullptr);
  doc->throwIfProblems();
  return std::move(*feed);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ImpedanceCli, SummaryWithModes) {
  const testing::ProgramRun run =
      runLvstab({"impedance", example(), "--fmin", "1", "--fmax", "100", "--points", "5", "--log"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("tank node 'lox_tank_bottom'"));
  EXPECT_THAT(run.out, HasSubstr("propulsion-only modes"));
  EXPECT_THAT(run.out, HasSubstr("zeta"));
  EXPECT_THAT(run.out, ::testing::Not(HasSubstr("nan")));
}

TEST(ImpedanceCli, JsonLayoutAndValues) {
  const std::filesystem::path dir = testing::makeTempDir("impedance-cli");
  const std::filesystem::path json = dir / "r.json";
  const std::filesystem::path csv = dir / "r.csv";
  const testing::ProgramRun run =
      runLvstab({"impedance", example(), "--fmin", "2", "--fmax", "50", "--points", "4", "--json",
                 json.string(), "--csv", csv.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json doc = nlohmann::json::parse(slurp(json));
  ASSERT_EQ(doc["frequency_hz"].size(), 4u);
  EXPECT_DOUBLE_EQ(doc["frequency_hz"][0].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(doc["frequency_hz"][3].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(doc["frequency_hz"][1].get<double>(), 18.0);  // linear grid
  ASSERT_EQ(doc["R"].size(), 4u);
  ASSERT_EQ(doc["R"][0].size(), 4u);
  ASSERT_EQ(doc["R"][0][0].size(), 2u);
  ASSERT_EQ(doc["R"][0][0][0].size(), 2u);
  // R[k][i][j] = [re, im] equals the library's R(j 2 pi f_k).
  const FeedSystem feed = exampleSystem();
  for (std::size_t k = 0; k < 4; ++k) {
    const double f = doc["frequency_hz"][k].get<double>();
    const MatrixXcd r = feed.velocityImpedance(Complex(0.0, radPerSecondFromHz(f)));
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 2; ++j) {
        const Complex z(doc["R"][k][i][j][0].get<double>(), doc["R"][k][i][j][1].get<double>());
        EXPECT_TRUE(testing::relativelyNear(z, r(i, j), 1e-14, 1e-300));
      }
    }
  }
  // CSV: magnitude and phase per entry, headers `name [unit]`, each number read back bit for
  // bit as the library's |R| and arg R at the grid frequency 2 + 16 k Hz.
  const io::CsvTable table = io::readCsv(csv);
  ASSERT_EQ(table.values.rows(), 4);
  ASSERT_EQ(table.values.cols(), 17);
  EXPECT_EQ(table.columns[0], "frequency [Hz]");
  for (Eigen::Index k = 0; k < 4; ++k) {
    const double f = 2.0 + (50.0 - 2.0) * (static_cast<double>(k) / 3.0);
    EXPECT_EQ(table.values(k, 0), f);
    const MatrixXcd r = feed.velocityImpedance(Complex(0.0, radPerSecondFromHz(f)));
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 2; ++j) {
        const std::string entry = "R" + std::to_string(i + 1) + std::to_string(j + 1);
        EXPECT_EQ(table.values(k, table.columnIndex(entry + "_abs [N s/m]")), std::abs(r(i, j)));
        EXPECT_EQ(table.values(k, table.columnIndex(entry + "_phase [deg]")),
                  std::arg(r(i, j)) * 180.0 / std::numbers::pi);
      }
    }
  }
}

TEST(ImpedanceCli, BadArguments) {
  const auto err = [](std::vector<std::string> args) {
    args.insert(args.begin(), {"impedance", example()});
    const testing::ProgramRun run = runLvstab(args);
    EXPECT_EQ(run.exit_code, 1) << run.err;
    return run.err;
  };
  EXPECT_THAT(err({"--fmin", "10", "--fmax", "5", "--points", "3"}), HasSubstr("--fmax"));
  EXPECT_THAT(err({"--fmin", "1", "--fmax", "5", "--points", "1"}), HasSubstr("--points"));
  EXPECT_THAT(err({"--fmin", "0", "--fmax", "5", "--points", "3", "--log"}), HasSubstr("--log"));
  // Output into a directory that does not exist: clear error, nothing written.
  EXPECT_THAT(err({"--fmin", "1", "--fmax", "5", "--points", "3", "--json", "/nonexistent/x.json"}),
              HasSubstr("/nonexistent"));
}

TEST(ImpedanceCli, BadModelNamesTheField) {
  const std::filesystem::path dir = testing::makeTempDir("impedance-cli-bad");
  std::string text = slurp(example());
  text.replace(text.find("{type: junction,"), 16, "{type: manifold,");
  const std::filesystem::path model = testing::writeTextFile(dir / "bad.yaml", text);
  const testing::ProgramRun run =
      runLvstab({"impedance", model.string(), "--fmin", "1", "--fmax", "5", "--points", "3"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("bad.yaml:"));
  EXPECT_THAT(run.err, HasSubstr("propulsion.feedline[1].type"));
}

}  // namespace
}  // namespace lvstab::propulsion
