#include <gtest/gtest.h>

#include "test_support.h"

namespace lvstab {
namespace {

using testing::runLvstab;

TEST(CheckCommand, ReportsFileLineAndFieldOfEveryProblem) {
  const auto dir = testing::makeTempDir("check");
  const auto model = testing::writeTextFile(dir / "bad.yaml", R"(structure:
  nodes: [{id: a, mass: 10.0}, {id: a, mass: 5.0}]
  springs: [{between: [a, pmup], stiffness: 1.0e6}]
)");
  const testing::ProgramRun run = runLvstab({"check", model.string()});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("bad.yaml:"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("structure.springs[0].between[1]"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("pmup"), std::string::npos) << run.err;
  std::filesystem::remove_all(dir);
}

TEST(CheckCommand, MalformedYamlIsAnInputError) {
  const auto dir = testing::makeTempDir("check");
  const auto model = testing::writeTextFile(dir / "bad.yaml", "structure: {nodes: [\n");
  const testing::ProgramRun run = runLvstab({"check", model.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("not well-formed"), std::string::npos) << run.err;
  std::filesystem::remove_all(dir);
}

TEST(CheckCommand, MissingFileIsAUsageError) {
  const testing::ProgramRun run = runLvstab({"check", "/nonexistent/model.yaml"});
  EXPECT_NE(run.exit_code, 0);
}

}  // namespace
}  // namespace lvstab
