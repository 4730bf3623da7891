// Command-line tests of `lvstab fit` (they run the built program, build/lvstab).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "fit_cases.h"
#include "test_support.h"

namespace lvstab::fit {
namespace {

using testing::runLvstab;

/// Writes a response as DATA.csv (17 significant digits).
std::filesystem::path writeCsv(const std::filesystem::path& path, const FrequencyResponse& data) {
  std::ostringstream out;
  out << "frequency_hz";
  for (Eigen::Index e = 0; e < data.entryCount(); ++e) out << ",re_" << e + 1 << ",im_" << e + 1;
  out << "\n# a comment line\n";
  const VectorXd f = data.frequencyHz();
  for (Eigen::Index k = 0; k < data.sampleCount(); ++k) {
    out << fmt::format("{:.17g}", f[k]);
    for (Eigen::Index e = 0; e < data.entryCount(); ++e) {
      out << fmt::format(",{:.17g},{:.17g}", data.samples(k, e).real(), data.samples(k, e).imag());
    }
    out << "\n";
  }
  return testing::writeTextFile(path, out.str());
}

nlohmann::json readJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

FrequencyResponse t1() { return testcases::caseT1().sample(testcases::linearHz(1.0, 500.0, 200)); }

TEST(FitCli, ToleranceFindsT1AndWritesJson) {
  const std::filesystem::path dir = testing::makeTempDir("fit_cli");
  const std::filesystem::path csv = writeCsv(dir / "t1.csv", t1());
  const std::filesystem::path json_path = dir / "out.json";
  const testing::ProgramRun run = runLvstab({"fit", csv.string(), "--tolerance", "1e-10",
                                             "--asymptote", "DE", "--json", json_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("order 6"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("60.000000"), std::string::npos) << run.out;  // a pole in Hz
  const nlohmann::json j = readJson(json_path);
  for (const char* key : {"poles", "residues", "D", "E", "rms_error", "relative_rms_error",
                          "iterations", "converged"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  ASSERT_EQ(j["poles"].size(), 6u);
  ASSERT_EQ(j["residues"].size(), 6u);
  EXPECT_EQ(j["residues"][0].size(), 4u);
  EXPECT_EQ(j["residues"][0][0].size(), 2u);
  EXPECT_EQ(j["D"].size(), 4u);
  EXPECT_EQ(j["E"].size(), 4u);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LT(j["relative_rms_error"].get<double>(), 1e-12);
  EXPECT_NEAR(j["D"][3].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["E"][0].get<double>(), 1e-4, 1e-12);
}

TEST(FitCli, FixedOrderBelowTheTruthConvergesWithExitZero) {
  const std::filesystem::path dir = testing::makeTempDir("fit_cli_order");
  const std::filesystem::path csv = writeCsv(dir / "t1.csv", t1());
  const testing::ProgramRun run = runLvstab({"fit", csv.string(), "--order", "4"});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  EXPECT_NE(run.out.find("order 4"), std::string::npos) << run.out;
}

TEST(FitCli, MissedToleranceIsANumericalFailureButWritesTheModel) {
  const std::filesystem::path dir = testing::makeTempDir("fit_cli_missed");
  const std::filesystem::path csv = writeCsv(dir / "t1.csv", t1());
  const std::filesystem::path json_path = dir / "out.json";
  // Without D and s E terms T1 cannot be fitted to 1e-9 with at most 6 poles.
  const testing::ProgramRun run =
      runLvstab({"fit", csv.string(), "--tolerance", "1e-9", "--max-order", "6", "--asymptote",
                 "none", "--json", json_path.string()});
  EXPECT_EQ(run.exit_code, 3) << run.out << run.err;
  EXPECT_NE(run.out.find("TOLERANCE NOT MET"), std::string::npos) << run.out;
  ASSERT_TRUE(std::filesystem::exists(json_path));
  EXPECT_FALSE(readJson(json_path)["target_reached"].get<bool>());
}

TEST(FitCli, BadInputsFailWithoutWritingAFile) {
  const std::filesystem::path dir = testing::makeTempDir("fit_cli_bad");
  const std::filesystem::path json_path = dir / "out.json";
  {  // wrong header
    const std::filesystem::path csv =
        testing::writeTextFile(dir / "header.csv", "frequency_hz,re_1,imag_1\n1,2,3\n");
    const testing::ProgramRun run = runLvstab({"fit", csv.string(), "--json", json_path.string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find("header.csv: columns 2 and 3: expected 're_1' and 'im_1'"),
              std::string::npos)
        << run.err;
  }
  {  // duplicate frequency
    FrequencyResponse data = t1();
    std::ostringstream text;
    text << "frequency_hz,re_1,im_1\n";
    for (int k = 0; k < 20; ++k) text << (k == 5 ? 5 : k + 1) << "," << k << ",1\n";
    const std::filesystem::path csv = testing::writeTextFile(dir / "dup.csv", text.str());
    const testing::ProgramRun run = runLvstab({"fit", csv.string(), "--json", json_path.string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find("dup.csv"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("strictly increasing"), std::string::npos) << run.err;
  }
  {  // NaN is refused by the CSV reader with its line
    const std::filesystem::path csv =
        testing::writeTextFile(dir / "nan.csv", "frequency_hz,re_1,im_1\n1,2,3\n2,nan,3\n3,1,1\n");
    const testing::ProgramRun run = runLvstab({"fit", csv.string(), "--json", json_path.string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find("nan.csv:3"), std::string::npos) << run.err;
  }
  {  // too few samples for the order
    const std::filesystem::path csv =
        testing::writeTextFile(dir / "few.csv", "frequency_hz,re_1,im_1\n1,2,3\n2,1,3\n3,1,1\n");
    const testing::ProgramRun run =
        runLvstab({"fit", csv.string(), "--order", "6", "--json", json_path.string()});
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_NE(run.err.find("need at least 8 frequency samples, found 3"), std::string::npos)
        << run.err;
  }
  {  // usage errors
    const std::filesystem::path csv = writeCsv(dir / "t1.csv", t1());
    EXPECT_EQ(runLvstab({"fit", csv.string(), "--order", "4", "--tolerance", "1e-3"}).exit_code, 2);
    EXPECT_EQ(runLvstab({"fit", csv.string(), "--asymptote", "E"}).exit_code, 2);
  }
  EXPECT_FALSE(std::filesystem::exists(json_path));
}

}  // namespace
}  // namespace lvstab::fit

namespace lvstab::fit {
namespace {

/// Issue 17: the velocity impedance of examples/stage1_60s_distributed.yaml divided by s,
/// 400 samples 1-80 Hz (from `lvstab impedance --json`), as a fit CSV.
std::filesystem::path rocketOverS(const std::filesystem::path& dir) {
  const std::filesystem::path json_path = dir / "impedance.json";
  const testing::ProgramRun run =
      runLvstab({"impedance", testing::sourcePath("examples/stage1_60s_distributed.yaml").string(),
                 "--fmin", "1", "--fmax", "80", "--points", "400", "--json", json_path.string()});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  const nlohmann::json j = readJson(json_path);
  const auto& f = j["frequency_hz"];
  const auto& r = j["R"];
  const Eigen::Index k = static_cast<Eigen::Index>(f.size());
  const Eigen::Index rows = static_cast<Eigen::Index>(r[0].size());
  const Eigen::Index cols = static_cast<Eigen::Index>(r[0][0].size());
  VectorXd f_hz(k);
  MatrixXcd samples(k, rows * cols);
  for (Eigen::Index i = 0; i < k; ++i) {
    f_hz[i] = f[static_cast<std::size_t>(i)].get<double>();
    const Complex s(0.0, kTwoPi * f_hz[i]);
    for (Eigen::Index e = 0; e < rows * cols; ++e) {
      const auto& z = r[static_cast<std::size_t>(i)][static_cast<std::size_t>(e / cols)]
                       [static_cast<std::size_t>(e % cols)];
      samples(i, e) = Complex(z[0].get<double>(), z[1].get<double>()) / s;
    }
  }
  return writeCsv(dir / "rocket_over_s.csv",
                  FrequencyResponse::fromHz(f_hz, samples, 1, rows * cols));
}

TEST(FitCli, RocketFitsAtOrders20And24AreUsableAndExitZero) {
  const std::filesystem::path dir = testing::makeTempDir("fit_cli_rocket");
  const std::filesystem::path csv = rocketOverS(dir);
  // Accuracy the fits reach (issue 17: 4.4e-10 at order 20, better at 24), with margin.
  constexpr double kOrder20Accuracy = 1e-8;
  constexpr double kOrder24Accuracy = 1e-9;
  for (const auto& [order, accuracy] :
       {std::pair{20, kOrder20Accuracy}, std::pair{24, kOrder24Accuracy}}) {
    const std::filesystem::path json_path = dir / fmt::format("order{}.json", order);
    const testing::ProgramRun run = runLvstab(
        {"fit", csv.string(), "--order", std::to_string(order), "--json", json_path.string()});
    EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
    EXPECT_NE(run.out.find("model usable"), std::string::npos) << run.out;
    const nlohmann::json j = readJson(json_path);
    EXPECT_TRUE(j["usable"].get<bool>()) << j["message"];
    EXPECT_LT(j["relative_rms_error"].get<double>(), accuracy) << j["message"];
    // The reported residues keep the accuracy the solve claims.
    EXPECT_LT(j["evaluated_relative_error"].get<double>(),
              10.0 * std::max(j["claimed_relative_error"].get<double>(), 1e-13));
  }
}

TEST(FitCli, NoisyDataStopAtTheNoiseFloor) {
  const std::filesystem::path dir = testing::makeTempDir("fit_cli_noise");
  const std::filesystem::path csv = writeCsv(dir / "noisy.csv", testcases::noisySixPoles());
  const std::filesystem::path json_path = dir / "out.json";
  const testing::ProgramRun run =
      runLvstab({"fit", csv.string(), "--tolerance", "1e-6", "--json", json_path.string()});
  EXPECT_EQ(run.exit_code, 3) << run.out << run.err;  // the tolerance is not met
  EXPECT_NE(run.out.find("noise floor"), std::string::npos) << run.out;
  const nlohmann::json j = readJson(json_path);
  EXPECT_TRUE(j["noise_floor"].get<bool>());
  // The error stops improving at the true order, 6: the search stops within 2 of it.
  constexpr int kTrueOrder = 6;
  EXPECT_LE(std::abs(j["noise_floor_order"].get<int>() - kTrueOrder), 2) << run.out;
  EXPECT_TRUE(j["usable"].get<bool>());
}

/// Writes poles as a --poles CSV (re, im in rad/s).
std::filesystem::path writePoles(const std::filesystem::path& path,
                                 const std::vector<Complex>& poles) {
  std::string text = "re [rad/s],im [rad/s]\n";
  for (const Complex& p : poles) text += fmt::format("{:.17g},{:.17g}\n", p.real(), p.imag());
  return testing::writeTextFile(path, text);
}

// Given the true poles of T1, the residues reproduce the data to rounding: exit 0.
TEST(FitCli, GivenTruePolesFitTheResiduesExactly) {
  const auto dir = testing::makeTempDir("fit_cli_poles");
  const std::filesystem::path csv = writeCsv(dir / "t1.csv", t1());
  const std::filesystem::path poles = writePoles(dir / "poles.csv", testcases::caseT1().poles);
  const std::filesystem::path json = dir / "fit.json";
  const auto run = runLvstab({"fit", csv.string(), "--poles", poles.string(), "--asymptote", "DE",
                              "--json", json.string()});
  EXPECT_EQ(run.exit_code, 0) << run.out << run.err;
  constexpr double kRounding = 1e-10;  // relative, 17-digit CSV data
  EXPECT_LT(readJson(json)["relative_rms_error"].get<double>(), kRounding) << run.out;
}

// A fit whose accuracy is really lost: 24 pole pairs given in two clusters 1e-12 apart
// (60 and 250 Hz). The least-squares solve claims a few per cent, the model evaluated with
// the reported residues is off by many orders of magnitude: ill-conditioned, not usable, exit 3.
TEST(FitCli, ClusteredGivenPolesLoseTheirAccuracyAndExitThree) {
  const auto dir = testing::makeTempDir("fit_cli_clustered");
  const std::filesystem::path csv = writeCsv(dir / "t1.csv", t1());
  constexpr int kPairs = 24;
  constexpr double kClusterSpacing = 1e-12;
  std::vector<Complex> clustered;
  for (int p = 0; p < kPairs; ++p) {
    const double f_hz = (p < kPairs / 2 ? 60.0 : 250.0) * (1.0 + kClusterSpacing * (p % 6));
    const Complex a = 2.0 * std::numbers::pi * f_hz * Complex(-0.05, 1.0);
    clustered.push_back(a);
    clustered.push_back(std::conj(a));
  }
  const std::filesystem::path poles = writePoles(dir / "clustered.csv", clustered);
  const std::filesystem::path json = dir / "fit.json";
  const auto run = runLvstab({"fit", csv.string(), "--poles", poles.string(), "--asymptote", "DE",
                              "--json", json.string()});
  EXPECT_EQ(run.exit_code, 3) << run.out << run.err;
  EXPECT_NE(run.err.find("lvstab fit: failed (ill-conditioned)"), std::string::npos) << run.err;
  const nlohmann::json j = readJson(json);
  EXPECT_FALSE(j["usable"].get<bool>());
  constexpr double kLost = 10.0;  // VectorFitOptions::max_accuracy_loss, the documented rule
  EXPECT_GT(j["evaluated_relative_error"].get<double>(),
            kLost * j["claimed_relative_error"].get<double>());
}

}  // namespace
}  // namespace lvstab::fit
