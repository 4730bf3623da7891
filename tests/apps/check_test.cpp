#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <utility>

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

TEST(CheckCommand, MissingFileIsAModelFileError) {
  const testing::ProgramRun run = runLvstab({"check", "/nonexistent/model.yaml"});
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_NE(run.err.find("/nonexistent/model.yaml: no such file"), std::string::npos) << run.err;
}

/// The default example with `from` replaced by `to` (which must occur in it).
std::filesystem::path editedExample(const std::string& example, const std::string& from,
                                    const std::string& to) {
  std::ifstream in(testing::sourcePath("examples/" + example));
  std::stringstream text;
  text << in.rdbuf();
  std::string model = text.str();
  const std::size_t at = model.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) model.replace(at, from.size(), to);
  const auto dir = testing::makeTempDir("check_edit");
  return testing::writeTextFile(dir / example, model);
}

TEST(CheckCommand, ReadsThePogoSection) {
  for (const auto& [to, expected] :
       {std::pair{"fmax_hz: 0", "pogo.fmax_hz: expected a positive number, found '0'"},
        std::pair{"fmax_hz: .nan", "pogo.fmax_hz: expected a positive number"},
        std::pair{"fmax_hz: abc", "pogo.fmax_hz: expected a positive number, found 'abc'"},
        std::pair{"fmax_hz: 60.0\n  colour: red", "unknown key 'colour'"}}) {
    const auto model = editedExample("stage1_60s.yaml", "fmax_hz: 60.0", to);
    const testing::ProgramRun run = runLvstab({"check", model.string()});
    EXPECT_EQ(run.exit_code, 1) << to << "\n" << run.out << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << to << "\n" << run.err;
  }
}

TEST(CheckCommand, RunsTheFlightChecksOfEveryTime) {
  // The gimbal forward of the CG: found by `flight` at evaluation time, now by `check`.
  const auto model = editedExample("flight_slosh_engine_frozen.yaml", "gimbal_station: 0.0",
                                   "gimbal_station: 25.0");
  const testing::ProgramRun run = runLvstab({"check", model.string()});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("the gimbal must be aft of the CG"), std::string::npos) << run.err;
}

TEST(CheckCommand, EmptyNodeIdOfASpringIsAnError) {
  const auto model = editedExample("stage1_60s.yaml", "between: [engine_mount, aft_skirt]",
                                   "between: ['', aft_skirt]");
  const testing::ProgramRun run = runLvstab({"check", model.string()});
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find("structure.springs[1].between[0]: expected a node id, found an empty"),
            std::string::npos)
      << run.err;
}

TEST(CheckCommand, QuotedNumbersAndImplausibleValuesAreErrors) {
  const auto quoted = editedExample("stage1_60s.yaml", "density: 1140.0", "density: '1140'");
  const testing::ProgramRun q = runLvstab({"check", quoted.string()});
  EXPECT_EQ(q.exit_code, 1);
  EXPECT_NE(q.err.find("propulsion.density: expected a positive number, found the quoted"),
            std::string::npos)
      << q.err;
  const auto light = editedExample("stage1_60s.yaml", "density: 1140.0", "density: 0.01");
  const testing::ProgramRun l = runLvstab({"check", light.string()});
  EXPECT_EQ(l.exit_code, 1);
  EXPECT_NE(l.err.find("'0.01' is outside the plausible range [1, 30000] kg/m^3"),
            std::string::npos)
      << l.err;
  const auto allowed = editedExample("stage1_60s.yaml", "density: 1140.0", "density: 0.01");
  std::ofstream(allowed, std::ios::app) << "allow_implausible: true\n";
  const testing::ProgramRun a = runLvstab({"check", allowed.string()});
  EXPECT_EQ(a.exit_code, 0) << a.err;
}

}  // namespace
}  // namespace lvstab
