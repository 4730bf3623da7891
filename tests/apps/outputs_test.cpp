// Exit codes of bad option values and the all-or-none outputs (cli::RunOutputs).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace lvstab {
namespace {

using testing::runLvstab;

const std::string kFlightModel = "examples/flight_slosh_engine.yaml";
const std::string kPogoModel = "examples/stage1_60s.yaml";

std::vector<std::string> filesIn(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) names.push_back(entry.path().filename().string());
  }
  return names;
}

TEST(Outputs, AnUnwritableTargetFailsBeforeTheRunAndNothingIsWritten) {
  const auto dir = testing::makeTempDir("outputs");
  const testing::ProgramRun run = runLvstab(
      {"flight", testing::sourcePath(kFlightModel).string(), "--csv", (dir / "pp").string(),
       "--frequency-csv", (dir / "f.csv").string(), "--json", (dir / "nodir" / "x.json").string()});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("--json"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("does not exist"), std::string::npos) << run.err;
  EXPECT_EQ(run.out, "");  // nothing was computed
  EXPECT_TRUE(filesIn(dir).empty());
  std::filesystem::remove_all(dir);
}

TEST(Outputs, EveryFileOfASuccessfulRunIsWritten) {
  const auto dir = testing::makeTempDir("outputs");
  const testing::ProgramRun run =
      runLvstab({"flight", testing::sourcePath(kFlightModel).string(), "--time", "0", "--csv",
                 (dir / "pp").string(), "--frequency-csv", (dir / "f.csv").string(), "--json",
                 (dir / "x.json").string()});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"pp_attitude_step.csv", "f.csv", "x.json"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / name)) << name;
  }
  std::filesystem::remove_all(dir);
}

TEST(Outputs, SweepRejectsTheFrequencyResponseOutput) {
  for (const char* option : {"--frequency-csv"}) {
    const testing::ProgramRun run = runLvstab(
        {"flight", testing::sourcePath(kFlightModel).string(), "--sweep", "0:1:2", option, "x"});
    EXPECT_EQ(run.exit_code, 2) << option << run.err;
    EXPECT_NE(run.err.find("excludes"), std::string::npos) << run.err;
  }
}

TEST(Outputs, NonFiniteAndOutOfRangeOptionsAreUsageErrors) {
  const std::string flight = testing::sourcePath(kFlightModel).string();
  const std::string pogo = testing::sourcePath(kPogoModel).string();
  const std::vector<std::vector<std::string>> cases = {
      {"flight", flight, "--time", "inf"},       {"flight", flight, "--time", "nan"},
      {"flight", flight, "--time", "-5"},        {"flight", flight, "--duration", "0"},
      {"flight", flight, "--duration", "1e300"}, {"pogo", pogo, "--fmax", "nan"},
      {"pogo", pogo, "--fmax", "inf"},           {"pogo", pogo, "--fmin", "-1"},
      {"pogo", pogo, "--fit-tolerance", "nan"}};
  for (const std::vector<std::string>& args : cases) {
    const testing::ProgramRun run = runLvstab(args);
    EXPECT_EQ(run.exit_code, 2) << args[2] << " " << args[3] << "\n" << run.err;
    EXPECT_NE(run.err.find("expected a finite number in"), std::string::npos) << run.err;
    // The bounds are printed short (%g), never as 300 digits.
    EXPECT_LT(run.err.size(), 400u) << run.err;
  }
}

TEST(Outputs, MissingModelFileIsAnInputError) {
  for (const char* command : {"pogo", "flight", "modes"}) {
    const testing::ProgramRun run = runLvstab({command, "/nonexistent/model.yaml"});
    EXPECT_EQ(run.exit_code, 1) << command << run.err;
    EXPECT_NE(run.err.find("no such file"), std::string::npos) << run.err;
  }
}

}  // namespace
}  // namespace lvstab
