// lvstab pogo — the command line: table, verdict, JSON, bad options.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

using lvstab::testing::runLvstab;
using lvstab::testing::sourcePath;

TEST(PogoCli, DefaultExamplePrintsTableAndVerdict) {
  const auto run = runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("VERDICT: POGO STABLE in 1.00-60.00 Hz"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("continues from (coupling -> 0)"), std::string::npos);
  EXPECT_NE(run.out.find("completeness: complete"), std::string::npos) << run.out;
}

TEST(PogoCli, UnstableExampleIsReportedUnstable) {
  const auto run = runLvstab({"pogo", sourcePath("examples/stage1_60s_unstable.yaml").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("VERDICT: POGO UNSTABLE"), std::string::npos) << run.out;
}

// Writes `examples/NAME` with `kinematics: seed` added to its propulsion section.
std::filesystem::path seedVersion(const std::string& name) {
  std::ifstream in(sourcePath("examples/" + name));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "propulsion:\n";
  yaml.insert(yaml.find(key) + key.size(), "  kinematics: seed\n");
  return lvstab::testing::writeTextFile(lvstab::testing::makeTempDir("pogo_seed") / name, yaml);
}

nlohmann::json runJson(const std::filesystem::path& model, const std::vector<std::string>& extra,
                       std::string* out) {
  const auto path = lvstab::testing::makeTempDir("pogo_verdict") / "out.json";
  std::vector<std::string> args = {"pogo", model.string(), "--json", path.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto run = runLvstab(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  *out = run.out;
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The verdict sees every root: growing roots outside the band are named and make the
// vehicle unstable even when the band alone is stable (issue 10, point 2).
TEST(PogoCli, VerdictNamesGrowingRootsOutsideTheBand) {
  std::string out;
  const nlohmann::json j = runJson(sourcePath("examples/stage1_60s_unstable.yaml"),
                                   {"--fmin", "20", "--fmax", "59"}, &out);
  EXPECT_EQ(out.find("POGO STABLE"), std::string::npos) << out;
  EXPECT_NE(out.find("VERDICT: POGO UNSTABLE: 2 growing root(s)"), std::string::npos) << out;
  EXPECT_NE(out.find("(18.818 Hz, damping ratio -0.0022, outside the band)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("(61.113 Hz, damping ratio -0.0039, outside the band)"), std::string::npos)
      << out;
  EXPECT_NE(out.find("the band 20.00-59.00 Hz alone is stable"), std::string::npos) << out;
  EXPECT_FALSE(j["stable"].get<bool>());
  EXPECT_TRUE(j["band_stable"].get<bool>());
  int growing = 0;
  for (const auto& e : j["eigenvalues"]) {
    if (e["growing"].get<bool>()) {
      ++growing;
      EXPECT_FALSE(e["in_band"].get<bool>());
      EXPECT_GT(e["real"].get<double>(), 0.0);
    }
  }
  EXPECT_EQ(growing, 2);
}

// --margins selects the roots that get margins: none, the band roots and every growing root
// (band, the default), every converged oscillatory root (all). The unstable example in
// 20-59 Hz has growing roots outside the band and damped ones outside it too.
TEST(PogoCli, MarginsOptionSelectsTheRoots) {
  const std::filesystem::path model = sourcePath("examples/stage1_60s_unstable.yaml");
  std::string out;
  const auto count = [](const nlohmann::json& j, auto&& which) {
    int n = 0;
    for (const auto& e : j["eigenvalues"]) n += which(e) ? 1 : 0;
    return n;
  };
  const auto has = [](const nlohmann::json& e) { return !e["margins"].is_null(); };
  const auto outside = [](const nlohmann::json& e) {
    return e["kind"] == "outside band" && e["converged"].get<bool>();
  };
  const std::vector<std::string> band = {"--fmin", "20", "--fmax", "59", "--margins"};
  const auto with = [&](const std::string& scope) {
    std::vector<std::string> extra = band;
    extra.push_back(scope);
    return runJson(model, extra, &out);
  };
  const nlohmann::json none = with("none");
  EXPECT_EQ(count(none, has), 0);
  const nlohmann::json banded = with("band");
  for (const auto& e : banded["eigenvalues"]) {
    const bool wanted = e["converged"].get<bool>() &&
                        (e["in_band"].get<bool>() || (outside(e) && e["growing"].get<bool>()));
    EXPECT_EQ(has(e), wanted) << e.dump();
  }
  const nlohmann::json all = with("all");
  int outside_damped = 0;
  for (const auto& e : all["eigenvalues"]) {
    if (e["in_band"].get<bool>() || outside(e)) {
      EXPECT_TRUE(has(e)) << e.dump();
    }
    outside_damped += outside(e) && !e["growing"].get<bool>() ? 1 : 0;
  }
  EXPECT_GT(outside_damped, 0);  // so that all and band differ on this case
  EXPECT_EQ(count(all, has), count(banded, has) + outside_damped);
  // The roots themselves do not depend on the scope.
  ASSERT_EQ(none["eigenvalues"].size(), all["eigenvalues"].size());
  for (std::size_t i = 0; i < none["eigenvalues"].size(); ++i) {
    EXPECT_EQ(none["eigenvalues"][i]["real"], all["eigenvalues"][i]["real"]);
    EXPECT_EQ(none["eigenvalues"][i]["imag"], all["eigenvalues"][i]["imag"]);
  }
}

// The analysis' warnings are in the JSON as well as on stderr: a band above the structure's
// highest mode (258 Hz) but inside the lumped feed system's (1241 Hz) is such a warning.
TEST(PogoCli, JsonCarriesTheWarnings) {
  std::string out;
  const nlohmann::json plain = runJson(sourcePath("examples/stage1_60s.yaml"), {}, &out);
  ASSERT_TRUE(plain["warnings"].is_array());
  EXPECT_TRUE(plain["warnings"].empty());
  const nlohmann::json wide =
      runJson(sourcePath("examples/stage1_60s.yaml"), {"--fmax", "300"}, &out);
  ASSERT_EQ(wide["warnings"].size(), 1U) << wide["warnings"].dump();
  EXPECT_NE(wide["warnings"][0].get<std::string>().find(
                "reaches above the structure's highest mode (258.2 Hz)"),
            std::string::npos);
}

// Writes examples/NAME with `from` replaced by `to`.
std::filesystem::path variant(const std::string& name, const std::string& from,
                              const std::string& to) {
  std::ifstream in(sourcePath("examples/" + name));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  yaml.replace(at, from.size(), to);
  return lvstab::testing::writeTextFile(lvstab::testing::makeTempDir("pogo_variant") / name, yaml);
}

double leastDampedBandFrequencyHz(const nlohmann::json& j) {
  double zeta = 1e300, f = 0.0;
  for (const auto& e : j["eigenvalues"]) {
    if (e["in_band"].get<bool>() && e["damping_ratio"].get<double>() < zeta) {
      zeta = e["damping_ratio"].get<double>();
      f = e["frequency_hz"].get<double>();
    }
  }
  return f;
}

// Honest lumping: the default example's least damped band root agrees with its twin whose
// suction line is a distributed line within 1 %; the lumping warning fires on the old
// 4-segment line and is silent on the shipped one (segments: auto).
TEST(PogoCli, DefaultExampleIsNotALumpingArtefact) {
  constexpr double kTwinTolerance = 0.01;
  const std::string line =
      "{type: line, length: 12.0, area: 0.13, wave_speed: 900.0, "
      "resistance: 1.5e5, segments: auto}";
  std::string out;
  const nlohmann::json shipped = runJson(sourcePath("examples/stage1_60s.yaml"), {}, &out);
  EXPECT_EQ(out.find("WARNING: lumping"), std::string::npos) << out;
  EXPECT_NE(out.find("lumped line feedline[0]: 52 segment(s), 65.000 per wavelength at 60.00 Hz"),
            std::string::npos)
      << out;
  const nlohmann::json twin =
      runJson(variant("stage1_60s.yaml", line,
                      "{type: distributed_line, length: 12.0, area: 0.13, wave_speed: 900.0, "
                      "resistance: 1.5e5}"),
              {}, &out);
  const double f = leastDampedBandFrequencyHz(shipped), f_twin = leastDampedBandFrequencyHz(twin);
  EXPECT_NEAR(f / f_twin, 1.0, kTwinTolerance) << f << " Hz against " << f_twin << " Hz";
  const std::string old_line =
      "{type: line, length: 12.0, area: 0.13, wave_speed: 900.0, "
      "resistance: 1.5e5, segments: 4}";
  const nlohmann::json old = runJson(variant("stage1_60s.yaml", line, old_line), {}, &out);
  EXPECT_NE(out.find("WARNING: lumping: feedline[0] differs from the distributed line by"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("Use segments: 52"), std::string::npos) << out;
  EXPECT_TRUE(old["lumping"][0]["warning"].get<bool>());
  EXPECT_FALSE(shipped["lumping"][0]["warning"].get<bool>());
  // The old version's least damped root (55.6 Hz) is the artefact.
  EXPECT_GT(std::abs(leastDampedBandFrequencyHz(old) / f_twin - 1.0), kTwinTolerance);
}

// A positive near-zero root beyond the tolerance is growing, not "rigid body": the seed's
// equations give +0.098 rad/s on the default example; relative kinematics none.
TEST(PogoCli, PositiveNearZeroRootIsGrowing) {
  std::string out;
  const nlohmann::json seed = runJson(seedVersion("stage1_60s.yaml"), {}, &out);
  EXPECT_FALSE(seed["stable"].get<bool>());
  EXPECT_TRUE(seed["band_stable"].get<bool>());
  EXPECT_NE(out.find("0.0978 + 0.0000j"), std::string::npos) << out;
  EXPECT_NE(out.find("break Galilean invariance"), std::string::npos) << out;
  const nlohmann::json rel = runJson(sourcePath("examples/stage1_60s.yaml"), {}, &out);
  EXPECT_TRUE(rel["stable"].get<bool>()) << out;
  const double radius = rel["near_zero_radius_rad_s"].get<double>();
  EXPECT_DOUBLE_EQ(radius, 1e-6 * 2.0 * 3.14159265358979323846 * 60.0);
  for (const auto& e : rel["eigenvalues"]) {
    const double m = std::hypot(e["real"].get<double>(), e["imag"].get<double>());
    if (m < 1.0) {
      EXPECT_LT(m, radius) << e;
      EXPECT_EQ(e["kind"], "rigid body");
    }
  }
}

TEST(PogoCli, JsonHasTheDocumentedKeys) {
  const auto dir = lvstab::testing::makeTempDir("pogo_cli");
  const auto path = dir / "out.json";
  const auto run = runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string(), "--method",
                              "all", "--fmin", "2", "--fmax", "50", "--json", path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("Comparison (seed Table 1)"), std::string::npos);
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["method"], "all");
  EXPECT_EQ(j["band_hz"][0], 2.0);
  EXPECT_EQ(j["band_hz"][1], 50.0);
  EXPECT_TRUE(j["stable"].is_boolean());
  ASSERT_TRUE(j["eigenvalues"].is_array());
  ASSERT_FALSE(j["eigenvalues"].empty());
  bool band_part = true;
  for (const auto& e : j["eigenvalues"]) {
    for (const char* key : {"real", "imag", "frequency_hz", "damping_ratio", "stable", "residual"})
      EXPECT_TRUE(e.contains(key)) << key;
    EXPECT_GE(e["imag"].get<double>(), 0.0);
    // band roots first
    if (!e["in_band"].get<bool>()) band_part = false;
    if (!band_part) {
      EXPECT_FALSE(e["in_band"].get<bool>());
    }
  }
  for (const char* key : {"fast", "exact", "direct"}) EXPECT_TRUE(j["timing_s"].contains(key));
  EXPECT_TRUE(j.contains("comparison"));
  EXPECT_EQ(j["completeness"]["count"], j["completeness"]["found"]);
  // 64 samples, or a doubling of them (64 -> 127 -> 253 ...).
  const int samples = j["fit"]["samples"].get<int>();
  EXPECT_EQ((samples - 1) % 63, 0) << samples;
  EXPECT_GE(samples, 64);
}

/// A general lumped network: the fast method's R is the network's state space (the text and
/// JSON fit.source say so); an explicit --fit-order asks for the fit.
TEST(PogoCli, LumpedNetworkTakesRFromItsStateSpaceUnlessAnOrderIsGiven) {
  const std::string model = sourcePath("examples/stage1_lox_kerosene_engine_out.yaml").string();
  const auto dir = lvstab::testing::makeTempDir("pogo_cli_state_space");
  const std::string json = (dir / "r.json").string();
  const auto run = runLvstab({"pogo", model, "--margins", "none", "--json", json});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("fast method: R(s) from the network's state space"), std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("completeness: complete"), std::string::npos) << run.out;
  std::ifstream in(json);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["fit"]["source"], "state space");
  EXPECT_LE(j["max_fast_vs_exact"].get<double>(), 1e-6);
  const auto fitted = runLvstab({"pogo", model, "--margins", "none", "--fit-order", "30"});
  ASSERT_EQ(fitted.exit_code, 0) << fitted.err;
  EXPECT_NE(fitted.out.find("fast method: rational fit of R(s)/s of order 30"), std::string::npos)
      << fitted.out;
}

TEST(PogoCli, BadOptionsAreRejected) {
  const std::string model = sourcePath("examples/stage1_60s.yaml").string();
  const auto bad_method = runLvstab({"pogo", model, "--method", "newton"});
  EXPECT_NE(bad_method.exit_code, 0);
  const auto bad_band = runLvstab({"pogo", model, "--fmin", "50", "--fmax", "10"});
  EXPECT_EQ(bad_band.exit_code, 1);
  EXPECT_NE(bad_band.err.find("fmax"), std::string::npos) << bad_band.err;
  const auto dir = lvstab::testing::makeTempDir("pogo_cli_bad");
  const auto file = lvstab::testing::writeTextFile(
      dir / "bad.yaml",
      "structure:\n  nodes: [{id: a, mass: 1.0}, {id: b, mass: 1.0}]\n"
      "  springs: [{between: [a, b], stiffness: 1.0e6}]\n"
      "pogo:\n  fit_tolerance: -1.0\n  fmaxhz: 3\n");
  // Every problem of the file is reported (the vehicle is read whole before the analysis).
  const auto bad_file = runLvstab({"pogo", file.string()});
  EXPECT_EQ(bad_file.exit_code, 1);
  EXPECT_NE(bad_file.err.find("pogo.fit_tolerance"), std::string::npos) << bad_file.err;
  EXPECT_NE(bad_file.err.find("pogo.fmaxhz"), std::string::npos) << bad_file.err;
  const auto no_propulsion = lvstab::testing::writeTextFile(
      dir / "structure_only.yaml",
      "structure:\n  nodes: [{id: a, mass: 1.0}, {id: b, mass: 1.0}]\n"
      "  springs: [{between: [a, b], stiffness: 1.0e6}]\n");
  const auto missing = runLvstab({"pogo", no_propulsion.string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("needs the 'structure' and 'propulsion' sections"), std::string::npos)
      << missing.err;
}

TEST(PogoCli, BadPogoSectionNamesTheField) {
  const auto dir = lvstab::testing::makeTempDir("pogo_cli_section");
  std::ifstream in(sourcePath("examples/stage1_60s.yaml"));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  text.replace(text.find("  fmax_hz: 60.0"), 14, "  fmax_hz: 60.0\n  fit_samplez: 10");
  const auto file = lvstab::testing::writeTextFile(dir / "typo.yaml", text);
  const auto run = runLvstab({"pogo", file.string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("pogo.fit_samplez"), std::string::npos) << run.err;
  // A cap below the first grid is refused, naming both.
  std::string capped = buffer.str();
  const std::string line = "  fmax_hz: 60.0\n";
  capped.replace(capped.find(line), line.size(), line + "  max_fit_samples: 32\n");
  const auto capped_run =
      runLvstab({"pogo", lvstab::testing::writeTextFile(dir / "cap.yaml", capped).string()});
  EXPECT_EQ(capped_run.exit_code, 1) << capped_run.err;
  EXPECT_NE(capped_run.err.find("max_fit_samples: expected an integer in [fit_samples = 64"),
            std::string::npos)
      << capped_run.err;
}

// `examples/NAME` with `from` replaced by `to` and `allow_implausible: true` on top.
std::filesystem::path mutatedExample(const std::string& name, const std::string& from,
                                     const std::string& to, const std::string& tag) {
  std::ifstream in(sourcePath("examples/" + name));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::size_t at = yaml.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  yaml.replace(at, from.size(), to);
  return lvstab::testing::writeTextFile(lvstab::testing::makeTempDir(tag) / name,
                                        "allow_implausible: true\n" + yaml);
}

TEST(PogoCli, BandBeyondTheModelIsNotStable) {
  const auto run =
      runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string(), "--fmax", "1e5"});
  EXPECT_EQ(run.out.find("POGO STABLE"), std::string::npos) << run.out;
  EXPECT_EQ(run.exit_code, 3) << run.err;  // incomplete: not usable
  EXPECT_NE(run.err.find("exceeds what the model resolves"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("highest structural frequency is 258.2 Hz"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("highest feed-system frequency"), std::string::npos) << run.err;
}

TEST(PogoCli, MethodAllOnABandBeyondTheModelEndsAndIsNotStable) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto run = runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string(), "--fmax",
                              "1e5", "--method", "all"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  constexpr double kMinute = 60.0;  // the bound
  EXPECT_LT(seconds, kMinute);
  EXPECT_EQ(run.out.find("POGO STABLE"), std::string::npos) << run.out;
}

TEST(PogoCli, DirectMethodWarnsItCannotProveCompleteness) {
  const auto run =
      runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string(), "--method", "direct"});
  EXPECT_EQ(run.out.find("POGO STABLE"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("POGO NOT DECIDED"), std::string::npos) << run.out;
  EXPECT_NE(run.err.find("cannot prove completeness"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("lvstab pogo: incomplete"), std::string::npos) << run.err;
  EXPECT_EQ(run.exit_code, 3) << run.err;
}

// A count that does not match (at 1000 Hz the fit of R(s) misses a pole of R in the region):
// exit 3, and stderr says why (issue 15).
TEST(PogoCli, IncompleteCountExitsThreeAndSaysWhyOnStderr) {
  const auto run =
      runLvstab({"pogo", sourcePath("examples/stage1_60s.yaml").string(), "--fmax", "1000"});
  EXPECT_EQ(run.exit_code, 3) << run.out << run.err;
  EXPECT_NE(run.err.find("lvstab pogo: incomplete"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("count mismatch"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("POGO STABLE"), std::string::npos) << run.out;
}

TEST(PogoCli, TinyWaveSpeedIsIllConditioned) {
  const auto model = mutatedExample("stage1_60s.yaml", "wave_speed: 900.0", "wave_speed: 1e-300",
                                    "pogo_wave_speed");
  for (const char* command : {"pogo", "check"}) {
    const auto run = runLvstab({command, model.string()});
    EXPECT_EQ(run.exit_code, 1) << command << ": " << run.out << run.err;
    EXPECT_NE(run.err.find("ill-conditioned: the model's scales span 304 decades"),
              std::string::npos)
        << run.err;
    EXPECT_NE(run.err.find("feedline[0] (line).length / wave_speed"), std::string::npos) << run.err;
    EXPECT_EQ(run.out.find("POGO STABLE"), std::string::npos) << run.out;
  }
}

}  // namespace
}  // namespace lvstab

namespace {

using lvstab::testing::runLvstab;
using lvstab::testing::sourcePath;

// `lvstab pogo --sweep` (a file without tables over time: the same vehicle at every time):
// the JSON has one step per time and the tracked modes, the CSV one row per time and mode,
// the margins column of the band table is printed, and a bad sweep is an input error.
TEST(PogoCli, SweepWritesJsonAndCsvAndTheUnstableMarginsAreBelowOne) {
  const auto dir = lvstab::testing::makeTempDir("pogo_cli_sweep");
  const auto json_path = dir / "sweep.json";
  const auto csv_path = dir / "sweep.csv";
  const std::string model = sourcePath("examples/stage1_60s_unstable.yaml").string();
  const auto run = runLvstab({"pogo", model, "--sweep", "0:30:60", "--json", json_path.string(),
                              "--csv", csv_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("Tracked modes"), std::string::npos);
  EXPECT_NE(run.out.find("a root first grows at 0.00 s"), std::string::npos) << run.out;
  std::ifstream in(json_path);
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["steps"].size(), 3u);
  EXPECT_EQ(j["first_growth_time_s"], 0.0);
  ASSERT_FALSE(j["modes"].empty());
  int growing = 0;
  for (const auto& root : j["steps"][0]["roots"]) {
    // The others: a gain margin found is above 1 (or none within [1e-4, 1e4]).
    if (!root["growing"].get<bool>()) {
      if (root["margins"].is_object() && root["margins"]["gain"]["found"].get<bool>()) {
        EXPECT_GT(root["margins"]["gain"]["gain"].get<double>(), 1.0) << root["frequency_hz"];
      }
      continue;
    }
    ++growing;
    EXPECT_TRUE(root["mode"].is_number());
    ASSERT_TRUE(root["margins"]["gain"]["found"].get<bool>());
    EXPECT_LT(root["margins"]["gain"]["gain"].get<double>(), 1.0);
  }
  EXPECT_EQ(growing, 2);
  std::ifstream csv(csv_path);
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("time [s],mode [1],name,kind,frequency [Hz],damping_ratio [1]", 0), 0u)
      << header;
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_GE(rows, 3 * 5);  // three times, at least the five band roots each
  const auto one = runLvstab({"pogo", model});
  EXPECT_NE(one.out.find("g* (at Hz)"), std::string::npos);
  const auto bad = runLvstab({"pogo", model, "--sweep", "0:0:10"});
  EXPECT_EQ(bad.exit_code, 1) << bad.err;
  EXPECT_NE(bad.err.find("--sweep"), std::string::npos) << bad.err;
  const auto csv_alone = runLvstab({"pogo", model, "--csv", csv_path.string()});
  EXPECT_EQ(csv_alone.exit_code, 1);
}

}  // namespace
