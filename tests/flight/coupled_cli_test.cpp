// `lvstab flight` on a coupled model (examples/flight_coupled.yaml): each loop broken with the
// others closed, in text, JSON and the sweep; with zero couplings the JSON margins are the
// decoupled run's (`lvstab flight --plane pitch|yaw` on the same planes) to 1e-9.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace lvstab {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
using testing::runLvstab;
using testing::sourcePath;

constexpr double kMarginRelative = 1e-9;
constexpr double kMarginAbsolute = 1e-9;

json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::string exampleText() {
  std::ifstream in(sourcePath("examples/flight_coupled.yaml"));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

/// The lines from `from` (inclusive) to `to` (exclusive) removed.
std::string without(std::string text, const std::string& from, const std::string& to) {
  const std::size_t a = text.find(from);
  const std::size_t b = text.find(to, a);
  EXPECT_NE(a, std::string::npos) << from;
  EXPECT_NE(b, std::string::npos) << to;
  text.erase(a, b - a);
  return text;
}

TEST(FlightCoupledCli, ExampleReportsEveryLoopInTextAndJson) {
  const auto dir = testing::makeTempDir("flight_coupled_cli");
  const auto json_path = dir / "out.json";
  const auto freq_path = dir / "freq.csv";
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/flight_coupled.yaml").string(), "--json",
                 json_path.string(), "--frequency-csv", freq_path.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("coupled three-axis form"));
  EXPECT_THAT(run.out, HasSubstr("closed-loop poles of the coupled system"));
  for (const char* loop : {"pitch", "yaw", "roll"}) {
    EXPECT_THAT(run.out, HasSubstr(std::string(loop) + " loop broken at its actuator input"));
  }
  EXPECT_THAT(run.out, HasSubstr("[PASS] closed loop stable"));
  const json j = readJson(json_path);
  EXPECT_TRUE(j["coupled"].get<bool>());
  EXPECT_EQ(j["couplings"]["i_yz_kg_m2"].get<double>(), 2.0e5);
  EXPECT_EQ(j["couplings"]["cg_offset_y_m"].get<double>(), 0.05);
  EXPECT_TRUE(j["closed_loop_stable"].get<bool>());
  ASSERT_TRUE(j["loops"].contains("pitch") && j["loops"].contains("yaw") &&
              j["loops"].contains("roll"));
  const std::size_t poles = j["closed_loop_poles"].size();
  EXPECT_GT(poles, 0u);
  for (const char* loop : {"pitch", "yaw", "roll"}) {
    const json& l = j["loops"][loop];
    EXPECT_EQ(l["loop"], loop);
    EXPECT_FALSE(l["margins"].empty()) << loop;
    EXPECT_TRUE(l.contains("rigid_lower_gain_margin_db") && l.contains("disk_margin") &&
                l.contains("nyquist_distance") && l.contains("delay_margin_s"))
        << loop;
    EXPECT_EQ(l["closed_loop_poles"].size(), poles) << loop;
    EXPECT_EQ(l["stability"]["nyquist_closed_loop_unstable"].get<int>(),
              l["stability"]["eigenvalues_unstable_count"].get<int>())
        << loop;
  }
  std::ifstream csv(freq_path);
  std::string header;
  std::getline(csv, header);
  EXPECT_THAT(header, HasSubstr("loop,omega [rad/s]"));
}

TEST(FlightCoupledCli, SweepWritesEveryLoop) {
  const auto dir = testing::makeTempDir("flight_coupled_sweep");
  const auto json_path = dir / "sweep.json";
  const testing::ProgramRun run =
      runLvstab({"flight", sourcePath("examples/flight_coupled.yaml").string(), "--sweep", "0:1:2",
                 "--json", json_path.string(), "--csv", (dir / "s").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("flight-time sweep, coupled form, roll loop"));
  const json j = readJson(json_path);
  ASSERT_EQ(j["sweep"].size(), 3u);
  EXPECT_TRUE(j["sweep"][1]["loops"].contains("yaw"));
  std::ifstream csv(dir / "s_sweep.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_THAT(line, HasSubstr("time [s],loop"));
  int rows = 0;
  while (std::getline(csv, line)) rows += line.empty() ? 0 : 1;
  EXPECT_EQ(rows, 9);  // 3 times x 3 loops
}

TEST(FlightCoupledCli, OptionsOfTheDecoupledFormAreRejected) {
  const std::string model = sourcePath("examples/flight_coupled.yaml").string();
  const testing::ProgramRun plane = runLvstab({"flight", model, "--plane", "yaw"});
  EXPECT_EQ(plane.exit_code, 1);
  EXPECT_THAT(plane.err, HasSubstr("--plane yaw"));
}

TEST(FlightCoupledCli, CsvWritesTheCoupledTimeResponses) {
  const std::string model = sourcePath("examples/flight_coupled.yaml").string();
  const auto dir = testing::makeTempDir("flight_coupled_csv");
  const testing::ProgramRun run = runLvstab(
      {"flight", model, "--time", "60", "--duration", "2", "--csv", (dir / "r").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("coupled closed-loop time responses"));
  for (const char* input : {"attitude_step", "gust", "shear"}) {
    std::ifstream csv(dir / (std::string("r_") + input + ".csv"));
    ASSERT_TRUE(csv.good()) << input;
    std::string header;
    std::getline(csv, header);
    EXPECT_THAT(header, HasSubstr("pitch_theta [rad]")) << input;
    EXPECT_THAT(header, HasSubstr("yaw_delta_c [rad]")) << input;
    EXPECT_THAT(header, HasSubstr("roll_phi [rad]")) << input;
    int rows = 0;
    std::string line;
    while (std::getline(csv, line)) rows += line.empty() ? 0 : 1;
    EXPECT_EQ(rows, 2001) << input;  // 2 s at the default 1 ms step, both ends
  }
}

TEST(FlightCoupledCli, CheckCoversTheCoupledKeys) {
  const testing::ProgramRun ok =
      runLvstab({"check", sourcePath("examples/flight_coupled.yaml").string()});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_THAT(ok.out, HasSubstr("flight: coupled three-axis form"));
  const auto dir = testing::makeTempDir("flight_coupled_check");
  std::string bad = exampleText();
  bad.replace(bad.find("cg_offset_y: 0.05"), 17, "cg_offset_y: 50.0");
  write(dir / "bad.yaml", bad);
  const testing::ProgramRun run = runLvstab({"check", (dir / "bad.yaml").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("flight.couplings.cg_offset_y"));
}

TEST(FlightCoupledCli, ReportHasASectionPerLoop) {
  const auto dir = testing::makeTempDir("flight_coupled_report");
  const auto html = dir / "r.html";
  const auto data = dir / "r.json";
  const testing::ProgramRun run =
      runLvstab({"report", sourcePath("examples/flight_coupled.yaml").string(), "--output",
                 html.string(), "--json", data.string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("3 section(s)"));
  std::ifstream in(html);
  std::stringstream ss;
  ss << in.rdbuf();
  for (const char* loop : {"pitch", "yaw", "roll"}) {
    EXPECT_THAT(ss.str(), HasSubstr(std::string("Flight (coupled form): ") + loop + " loop"));
  }
  const testing::ProgramRun sweep =
      runLvstab({"report", sourcePath("examples/flight_coupled.yaml").string(), "--sweep", "0:1:1",
                 "--output", (dir / "s.html").string()});
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  EXPECT_THAT(sweep.out, HasSubstr("3 section(s)"));
}

void expectSameNumber(const json& a, const json& e, const std::string& what) {
  ASSERT_EQ(a.is_null(), e.is_null()) << what;
  if (e.is_null()) return;
  const double x = a.get<double>();
  const double y = e.get<double>();
  EXPECT_NEAR(x, y, kMarginAbsolute + kMarginRelative * std::abs(y)) << what;
}

// Zero couplings through the CLI: the coupled run's pitch and yaw loops carry the margins of
// the decoupled runs of the same planes.
TEST(FlightCoupledCli, ZeroCouplingsGiveTheDecoupledMargins) {
  const auto dir = testing::makeTempDir("flight_coupled_zero");
  const std::string zero = without(exampleText(), "  couplings:\n", "  roll:\n");
  write(dir / "zero.yaml", zero);
  write(dir / "planes.yaml",
        without(without(zero, "  coupled: true\n", "  roll:\n"), "  roll:\n", "  pitch:\n"));
  const testing::ProgramRun coupled = runLvstab(
      {"flight", (dir / "zero.yaml").string(), "--json", (dir / "coupled.json").string()});
  ASSERT_EQ(coupled.exit_code, 0) << coupled.err;
  const json c = readJson(dir / "coupled.json");
  for (const char* plane : {"pitch", "yaw"}) {
    const std::string out = (dir / (std::string(plane) + ".json")).string();
    const testing::ProgramRun run = runLvstab({"flight", (dir / "planes.yaml").string(), "--plane",
                                               plane, "--json", out, "--duration", "1"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const json e = readJson(out);
    const json& a = c["loops"][plane];
    ASSERT_EQ(a["margins"].size(), e["margins"].size()) << plane;
    for (std::size_t i = 0; i < e["margins"].size(); ++i) {
      EXPECT_EQ(a["margins"][i]["kind"], e["margins"][i]["kind"]) << plane << i;
      for (const char* key : {"frequency_rad_s", "gain_db", "phase_deg"}) {
        expectSameNumber(a["margins"][i][key], e["margins"][i][key], key);
      }
    }
    for (const char* key :
         {"rigid_gain_margin_db", "rigid_phase_margin_deg", "aero_gain_margin_db", "delay_margin_s",
          "rigid_lower_gain_margin_db", "rigid_upper_gain_margin_db"}) {
      expectSameNumber(a[key], e[key], key);
    }
    expectSameNumber(a["nyquist_distance"]["value"], e["nyquist_distance"]["value"], "nyquist");
    expectSameNumber(a["disk_margin"]["alpha"], e["disk_margin"]["alpha"], "disk");
  }
}

}  // namespace
}  // namespace lvstab
