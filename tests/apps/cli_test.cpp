#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "lvstab/version.h"
#include "test_support.h"

namespace lvstab {
namespace {

using testing::runLvstab;

/// The version in `project(lvstab VERSION x.y.z ...)` of the top-level CMakeLists.txt, read
/// here independently of the header CMake generates from it.
std::string projectVersion() {
  std::ifstream in(testing::sourcePath("CMakeLists.txt"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string content = text.str();
  std::smatch match;
  const std::regex pattern(R"(project\(lvstab\s+VERSION\s+([0-9]+\.[0-9]+\.[0-9]+))");
  return std::regex_search(content, match, pattern) ? match[1].str() : std::string("(not found)");
}

TEST(Cli, VersionIsTheProjectVersion) {
  const std::string expected = projectVersion();
  EXPECT_EQ(std::string(kVersion), expected);
  const testing::ProgramRun version = runLvstab({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.out, "lvstab " + expected + "\n");
}

TEST(Cli, Help) {
  const testing::ProgramRun help = runLvstab({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("lvstab"), std::string::npos);
}

TEST(Cli, NoCommandIsAUsageError) {
  const testing::ProgramRun run = runLvstab({});
  EXPECT_EQ(run.exit_code, 2);
}

}  // namespace
}  // namespace lvstab
