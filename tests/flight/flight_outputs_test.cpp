// The CSV files of `lvstab flight` (docs/flight.md): headers `name [unit]`, one column per
// value (one pair of columns per bending mode in a sweep), and numbers that read back bit
// for bit as the library's values.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "lvstab/flight.h"
#include "lvstab/io/document.h"
#include "lvstab/model/vehicle_file.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

using lvstab::testing::runLvstab;

/// A CSV file as text cells: the header and the rows (no quoting in these files).
struct TextCsv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::vector<std::string> splitCells(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

TextCsv readTextCsv(const std::filesystem::path& path) {
  std::ifstream in(path);
  TextCsv csv;
  std::string line;
  std::getline(in, line);
  csv.header = splitCells(line);
  while (std::getline(in, line)) csv.rows.push_back(splitCells(line));
  return csv;
}

/// strtod of a whole cell; the test fails on trailing text.
double parse(const std::string& cell) {
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  EXPECT_TRUE(!cell.empty() && *end == '\0') << "not a number: '" << cell << "'";
  return v;
}

/// Every header cell is `name [unit]` (or a bare name for text columns), name without spaces.
void expectHeaderConvention(const std::vector<std::string>& header) {
  const std::regex cell(R"(^(\S+)( \[([^\[\],"]+)\])?$)");
  for (const std::string& h : header) EXPECT_TRUE(std::regex_match(h, cell)) << "'" << h << "'";
}

/// flight_slosh_engine.yaml with a second bending mode.
std::filesystem::path twoBendingModel(const std::filesystem::path& dir) {
  std::ifstream in(lvstab::testing::sourcePath("examples/flight_slosh_engine.yaml"));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string second =
      "    - name: second\n"
      "      omega: 60.0\n"
      "      damping: 0.01\n"
      "      generalized_mass: 15000.0\n"
      "      at:\n"
      "        gimbal: {phi: 0.8, sigma: 0.1}\n"
      "        center_of_pressure: {phi: 0.3, sigma: -0.05}\n"
      "        attitude: {sigma: -0.02}\n"
      "        rate: {sigma: -0.02}\n"
      "        lox: {phi: 0.1, sigma: 0.02}\n"
      "        fuel: {phi: -0.3, sigma: 0.03}\n"
      "  actuator:";
  text.replace(text.find("  actuator:"), std::string("  actuator:").size(), second);
  return lvstab::testing::writeTextFile(dir / "two_bending.yaml", text);
}

PlaneModel pitchPlane(const std::filesystem::path& path) {
  const std::unique_ptr<io::Document> doc = model::openVehicleFile(path);
  const std::optional<FlightModel> m = readFlight(doc->root().child("flight"));
  doc->throwIfProblems();
  return m->planes.front();
}

TEST(FlightOutputs, SweepCsvHasOneColumnPerValueAndTheLibrarysNumbers) {
  const auto dir = lvstab::testing::makeTempDir("flight_sweep_csv");
  const std::filesystem::path model = twoBendingModel(dir);
  const lvstab::testing::ProgramRun run =
      runLvstab({"flight", model.string(), "--sweep", "0:0.5:1.5", "--csv", (dir / "s").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, ::testing::HasSubstr("bending 2 peak (dB)"));
  const TextCsv csv = readTextCsv(dir / "s_sweep.csv");
  expectHeaderConvention(csv.header);
  const std::vector<std::string> expected_header = {"time [s]",
                                                    "open_loop_unstable_poles [1]",
                                                    "closed_loop_unstable_eigenvalues [1]",
                                                    "nyquist_closed_loop_unstable [1]",
                                                    "closed_loop_stable [1]",
                                                    "status",
                                                    "rigid_gain_margin [dB]",
                                                    "rigid_lower_gain_margin [dB]",
                                                    "rigid_upper_gain_margin [dB]",
                                                    "rigid_phase_margin [deg]",
                                                    "aero_gain_margin [dB]",
                                                    "delay_margin [s]",
                                                    "nyquist_distance [1]",
                                                    "disk_margin_alpha [1]",
                                                    "bending_1_peak_gain [dB]",
                                                    "bending_1_peak_frequency [rad/s]",
                                                    "bending_2_peak_gain [dB]",
                                                    "bending_2_peak_frequency [rad/s]"};
  EXPECT_EQ(csv.header, expected_header);
  ASSERT_EQ(csv.rows.size(), 4U);

  // The library at the same times, in the same order (same workspace reuse as the command).
  const PlaneModel plane = pitchPlane(model);
  AnalysisWorkspace workspace;
  const AnalysisOptions options;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const std::vector<std::string>& row = csv.rows[i];
    ASSERT_EQ(row.size(), expected_header.size()) << "row " << i;
    const double time = parse(row[0]);
    EXPECT_EQ(time, 0.5 * static_cast<double>(i));
    const LoopAnalysis r = analyze(evaluate(plane, time), options, workspace);
    const auto optional = [&](std::size_t c, const std::optional<double>& v) {
      if (v) {
        EXPECT_EQ(parse(row[c]), *v) << expected_header[c] << " at " << time;
      } else {
        EXPECT_EQ(row[c], "") << expected_header[c] << " at " << time;
      }
    };
    EXPECT_EQ(parse(row[1]), r.open_loop_unstable);
    EXPECT_EQ(parse(row[2]), r.closed_loop_unstable_eigen);
    EXPECT_EQ(parse(row[3]), r.nyquist_unstable);
    EXPECT_EQ(parse(row[4]), r.closed_loop_stable ? 1.0 : 0.0);
    EXPECT_EQ(row[5], analysisStatusName(r.status));
    optional(6, r.rigid_gain_margin_db);
    optional(7, r.rigid_lower_gain_margin_db);
    optional(8, r.rigid_upper_gain_margin_db);
    optional(9, r.rigid_phase_margin_deg);
    optional(10, r.aero_gain_margin_db);
    optional(11, r.delay_margin_s);
    EXPECT_EQ(parse(row[12]), r.nyquist_distance);
    EXPECT_EQ(parse(row[13]), r.disk_margin);
    std::vector<const FlexibleModeSummary*> bending;
    for (const FlexibleModeSummary& m : r.flexible_modes) {
      if (!m.slosh) bending.push_back(&m);
    }
    ASSERT_EQ(bending.size(), 2U);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(parse(row[14 + 2 * k]), bending[k]->peak_gain_db);
      EXPECT_EQ(parse(row[15 + 2 * k]), bending[k]->peak_omega_rad_s);
    }
  }
}

TEST(FlightOutputs, FrequencyAndTimeResponseCsvReadBackBitForBit) {
  const auto dir = lvstab::testing::makeTempDir("flight_csv_bits");
  const std::filesystem::path model =
      lvstab::testing::sourcePath("examples/flight_slosh_engine.yaml");
  const lvstab::testing::ProgramRun run =
      runLvstab({"flight", model.string(), "--time", "0", "--points", "200", "--duration", "1",
                 "--frequency-csv", (dir / "L.csv").string(), "--csv", (dir / "r").string()});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const FrozenPlane frozen = evaluate(pitchPlane(model), 0.0);
  AnalysisOptions options;
  options.points = 200;
  const LoopAnalysis r = analyze(frozen, options);

  const TextCsv freq = readTextCsv(dir / "L.csv");
  expectHeaderConvention(freq.header);
  EXPECT_EQ(freq.header, (std::vector<std::string>{"omega [rad/s]", "L_re [1]", "L_im [1]",
                                                   "gain [dB]", "phase [deg]"}));
  ASSERT_EQ(freq.rows.size(), r.frequency_response.size());
  for (std::size_t i = 0; i < freq.rows.size(); ++i) {
    const FrequencyPoint& p = r.frequency_response[i];
    ASSERT_EQ(parse(freq.rows[i][0]), p.omega_rad_s) << i;
    ASSERT_EQ(parse(freq.rows[i][1]), p.L.real()) << i;
    ASSERT_EQ(parse(freq.rows[i][2]), p.L.imag()) << i;
    ASSERT_EQ(parse(freq.rows[i][3]), 20.0 * std::log10(std::abs(p.L))) << i;
    ASSERT_EQ(parse(freq.rows[i][4]), std::arg(p.L) * 180.0 / std::numbers::pi) << i;
  }

  ResponseOptions ropt;
  ropt.duration_s = 1.0;
  const TimeResponse step = simulate(frozen, ResponseInput::kAttitudeStep, ropt);
  const TextCsv time = readTextCsv(dir / "r_attitude_step.csv");
  expectHeaderConvention(time.header);
  EXPECT_EQ(time.header,
            (std::vector<std::string>{"time [s]", "theta [rad]", "theta_gyro [rad]", "alpha [rad]",
                                      "delta [rad]", "delta_c [rad]", "q_alpha [Pa rad]", "z [m]",
                                      "wind [m/s]", "xi_lox [m]", "xi_fuel [m]", "q_first [m]"}));
  ASSERT_EQ(static_cast<Eigen::Index>(time.rows.size()), step.samples.rows());
  for (Eigen::Index i = 0; i < step.samples.rows(); ++i) {
    for (Eigen::Index k = 0; k < step.samples.cols(); ++k) {
      ASSERT_EQ(parse(time.rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)]),
                step.samples(i, k))
          << time.header[static_cast<std::size_t>(k)] << " row " << i;
    }
  }
}

}  // namespace
}  // namespace lvstab::flight
