// Exit codes of the command line, mapped once from the result contract
// (apps/lvstab/command_registry.cpp): 0 ok, 3 a result that is not usable (or not what was
// asked), 5 with --fail-on-unstable when the analysis is complete and the vehicle is unstable
// or a requirement fails. The failures are said on stderr.
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "test_support.h"

namespace lvstab {
namespace {

using testing::runLvstab;

constexpr int kExitOk = 0;
constexpr int kExitNumericalFailure = 3;
constexpr int kExitUnstable = 5;

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The slosh-free flight example with another attitude gain (an aerodynamically unstable
/// vehicle: too little gain leaves the rigid-body divergence, a little more leaves it stable
/// with a rigid gain margin below the 6 dB requirement).
std::string flightWithAttitudeGain(const std::string& k_theta) {
  std::string text = readText(testing::sourcePath("examples/flight_slosh_engine_frozen.yaml"));
  const std::string key = "    k_theta: 1.2";
  const std::size_t at = text.find(key);
  EXPECT_NE(at, std::string::npos);
  text.replace(at, key.size(), "    k_theta: " + k_theta);
  return text;
}

TEST(ExitCodes, PogoUnstableExampleFailsOnlyWhenAsked) {
  const std::string model = testing::sourcePath("examples/stage1_60s_unstable.yaml").string();
  const testing::ProgramRun plain = runLvstab({"pogo", model});
  EXPECT_EQ(plain.exit_code, kExitOk) << plain.err;
  EXPECT_NE(plain.out.find("UNSTABLE"), std::string::npos);
  const testing::ProgramRun gated = runLvstab({"pogo", model, "--fail-on-unstable"});
  EXPECT_EQ(gated.exit_code, kExitUnstable) << gated.err;
  // stderr names the growing roots (the 18.8 Hz band root and the 61 Hz root above it).
  EXPECT_NE(gated.err.find("--fail-on-unstable"), std::string::npos) << gated.err;
  EXPECT_TRUE(std::regex_search(gated.err, std::regex(R"(18\.8\d* Hz grows)"))) << gated.err;
}

TEST(ExitCodes, PogoStableExamplePassesTheGate) {
  const std::string model = testing::sourcePath("examples/stage1_60s.yaml").string();
  const testing::ProgramRun gated = runLvstab({"pogo", model, "--fail-on-unstable"});
  EXPECT_EQ(gated.exit_code, kExitOk) << gated.err;
  EXPECT_TRUE(gated.err.empty()) << gated.err;
}

TEST(ExitCodes, FlightUnstableClosedLoop) {
  const auto dir = testing::makeTempDir("exit_codes_flight");
  const std::string model =
      testing::writeTextFile(dir / "low_gain.yaml", flightWithAttitudeGain("0.1")).string();
  const testing::ProgramRun plain = runLvstab({"flight", model});
  EXPECT_EQ(plain.exit_code, kExitOk) << plain.err;
  const testing::ProgramRun gated = runLvstab({"flight", model, "--fail-on-unstable"});
  EXPECT_EQ(gated.exit_code, kExitUnstable) << gated.err;
  EXPECT_NE(gated.err.find("closed loop UNSTABLE at t = 0 s"), std::string::npos) << gated.err;
}

TEST(ExitCodes, FlightRequirementFails) {
  const auto dir = testing::makeTempDir("exit_codes_requirement");
  const std::string model =
      testing::writeTextFile(dir / "gm.yaml", flightWithAttitudeGain("0.3")).string();
  const testing::ProgramRun gated = runLvstab({"flight", model, "--fail-on-unstable"});
  EXPECT_EQ(gated.exit_code, kExitUnstable) << gated.err;
  EXPECT_NE(gated.err.find("requirement 'rigid-body gain margin >= 6 dB' fails"), std::string::npos)
      << gated.err;
  const std::string good = testing::sourcePath("examples/flight_slosh_engine_frozen.yaml").string();
  const testing::ProgramRun pass = runLvstab({"flight", good, "--fail-on-unstable"});
  EXPECT_EQ(pass.exit_code, kExitOk) << pass.err;
}

TEST(ExitCodes, FlightSweepGatesOnTheFirstFailingTime) {
  const std::string model = testing::sourcePath("examples/greensite_lv.yaml").string();
  const testing::ProgramRun plain = runLvstab({"flight", model, "--sweep", "0:10:150"});
  EXPECT_EQ(plain.exit_code, kExitOk) << plain.err;
  const testing::ProgramRun gated =
      runLvstab({"flight", model, "--sweep", "0:10:150", "--fail-on-unstable"});
  EXPECT_EQ(gated.exit_code, kExitUnstable) << gated.err;
  EXPECT_TRUE(std::regex_search(gated.err, std::regex(R"(fails at t = \d+ s)"))) << gated.err;
}

TEST(ExitCodes, DispersionGate) {
  const auto dir = testing::makeTempDir("exit_codes_dispersion");
  const std::string model = testing::sourcePath("examples/stage1_60s.yaml").string();
  const std::string spread = testing::sourcePath("examples/stage1_60s_dispersions.yaml").string();
  // 0 growing of 8 samples has the 95 % Clopper-Pearson upper bound 1 - 0.025^(1/8) = 0.37: a
  // requirement P <= 0.01 cannot be shown with 8 samples, P <= 1 always holds.
  const testing::ProgramRun strict =
      runLvstab({"dispersion", model, "--dispersions", spread, "--samples", "8",
                 "--max-probability", "0.01", "--fail-on-unstable"});
  EXPECT_EQ(strict.exit_code, kExitUnstable) << strict.err;
  EXPECT_NE(strict.err.find("exceeds --max-probability"), std::string::npos) << strict.err;
  const testing::ProgramRun lax =
      runLvstab({"dispersion", model, "--dispersions", spread, "--samples", "8",
                 "--max-probability", "1", "--fail-on-unstable"});
  EXPECT_EQ(lax.exit_code, kExitOk) << lax.err;
}

TEST(ExitCodes, FitThatMissesItsGoalExitsThreeOnStderr) {
  // A 2-pole response with a +-1e-3 alternating perturbation cannot be fitted to 1e-9.
  const auto dir = testing::makeTempDir("exit_codes_fit");
  std::string csv = "frequency_hz,re_1,im_1\n";
  for (int k = 0; k < 60; ++k) {
    const double f = 1.0 + 0.5 * k;
    const double wobble = (k % 2 == 0 ? 1.0 : -1.0) * 1e-3;  // deterministic "noise"
    csv += std::to_string(f) + "," + std::to_string(1.0 / (1.0 + f * f / 100.0) + wobble) + "," +
           std::to_string(-0.1 * f / (1.0 + f * f / 100.0)) + "\n";
  }
  const std::string data = testing::writeTextFile(dir / "noisy.csv", csv).string();
  const testing::ProgramRun run =
      runLvstab({"fit", data, "--tolerance", "1e-9", "--max-order", "4"});
  EXPECT_EQ(run.exit_code, kExitNumericalFailure) << run.out << run.err;
  // The status (target not met, or not converged at the order where it stopped) on stderr.
  EXPECT_TRUE(std::regex_search(run.err, std::regex("^lvstab fit: (target not met|not converged)")))
      << run.err;
}

}  // namespace
}  // namespace lvstab
