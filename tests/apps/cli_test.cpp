#include <gtest/gtest.h>

#include "test_support.h"

namespace lvstab {
namespace {

using testing::runLvstab;

TEST(Cli, VersionAndHelp) {
  const testing::ProgramRun version = runLvstab({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_NE(version.out.find("lvstab 0.1.0"), std::string::npos) << version.out;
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
