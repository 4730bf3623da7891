// lvstab pogo — a measured feed element (R known only on the imaginary axis): the fast
// method on a table that samples a compliance exactly agrees with the exact method on the
// twin model with the analytic compliance; the other methods are refused by the CLI.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "lvstab/model/vehicle_file.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/vehicle.h"
#include "lvstab/propulsion/reader.h"
#include "lvstab/structure/structure_reader.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kFastVsExact = 1e-2;   // the criterion (paper: 1.13 %)
constexpr double kCompliance = 2.0e-8;  // m^3/Pa, ~10x the compliance of the main line
constexpr double kTableStepHz = 5.0;
constexpr double kTableMaxHz = 200.0;  // covers the default fit band [0.5, 90] Hz

// The shipped default vehicle with one more element after the junction.
std::string vehicleWith(const std::string& element) {
  std::ifstream in(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string anchor = "    - {type: junction, branches: 4}\n";
  const std::size_t at = text.find(anchor);
  EXPECT_NE(at, std::string::npos);
  text.insert(at + anchor.size(), "    - " + element + "\n");
  return text;
}

// T(j omega) of a compliance (docs/propulsion.md): p_out = p_in, q_out = q_in - s C p_in,
// i.e. T = [[1, 0], [-j omega C, 1]]. Every entry is linear in f, so the table's linear
// interpolation reproduces it exactly between the rows.
std::string complianceTable(double compliance) {
  std::string csv = "frequency_hz,re_T11,im_T11,re_T12,im_T12,re_T21,im_T21,re_T22,im_T22\n";
  for (double f = 0.0; f <= kTableMaxHz + 1e-9; f += kTableStepHz) {
    const double t21_imag = -2.0 * std::numbers::pi * f * compliance;
    csv += fmt::format("{:.17g},1,0,0,0,0,{:.17g},1,0\n", f, t21_imag);
  }
  return csv;
}

struct Models {
  std::filesystem::path analytic;
  std::filesystem::path measured;
};

Models writeModels(const std::string& tag) {
  const auto dir = lvstab::testing::makeTempDir(tag);
  Models m;
  lvstab::testing::writeTextFile(dir / "compliance.csv", complianceTable(kCompliance));
  m.measured = lvstab::testing::writeTextFile(
      dir / "measured.yaml", vehicleWith("{type: measured, file: compliance.csv}"));
  m.analytic = lvstab::testing::writeTextFile(
      dir / "analytic.yaml",
      vehicleWith(fmt::format("{{type: compliance, compliance: {:.17g}}}", kCompliance)));
  return m;
}

PogoResult analyzeFile(const std::filesystem::path& path, Method method) {
  const auto doc = model::openVehicleFile(path);
  const std::optional<structure::StructuralModel> structure =
      structure::readStructure(doc->root().child("structure"));
  const std::optional<propulsion::FeedSystem> feed = propulsion::readPropulsion(
      doc->root().child("propulsion"), structure ? &structure->dofLabels() : nullptr);
  const std::optional<PogoSettings> settings = readPogoSettings(doc->root().child("pogo"));
  doc->throwIfProblems();
  PogoOptions options = settings->options;
  options.method = method;
  return analyze(coupledProblem(*structure, *feed), options);
}

std::vector<Complex> bandRoots(const PogoResult& r) {
  std::vector<Complex> out;
  for (const Root& root : r.roots)
    if (root.kind == RootKind::kBand) out.push_back(root.s);
  return out;
}

TEST(MeasuredElement, FastOnTheTableMatchesExactOnTheAnalyticTwin) {
  const Models m = writeModels("pogo_measured");
  const PogoResult exact = analyzeFile(m.analytic, Method::kExact);
  ASSERT_EQ(exact.status, PogoStatus::kOk) << exact.fullReport();
  ASSERT_EQ(exact.exact->completeness.status, CompletenessStatus::kComplete) << exact.fullReport();
  const PogoResult fast = analyzeFile(m.measured, Method::kFast);
  ASSERT_EQ(fast.status, PogoStatus::kOk) << fast.fullReport();
  const std::vector<Complex> reference = bandRoots(exact);
  const std::vector<Complex> found = bandRoots(fast);
  ASSERT_GE(reference.size(), 4U);
  ASSERT_EQ(found.size(), reference.size()) << fast.fullReport() << "\n" << exact.fullReport();
  for (const Complex& s : reference) {
    double best = std::numeric_limits<double>::infinity();
    for (const Complex& z : found) best = std::min(best, std::abs(z - s) / std::abs(s));
    EXPECT_LE(best, kFastVsExact) << "exact root " << s << "\n" << fast.fullReport();
  }
  EXPECT_EQ(fast.stable, exact.stable);
}

TEST(MeasuredElement, TheAddedComplianceMovesTheRoots) {
  // Guards the comparison above: without the element the roots differ by more than the
  // tolerance, so a measured element that were ignored would fail it.
  const PogoResult base =
      analyzeFile(lvstab::testing::sourcePath("examples/stage1_60s.yaml"), Method::kExact);
  const PogoResult twin = analyzeFile(writeModels("pogo_measured_base").analytic, Method::kExact);
  double worst = 0.0;
  for (const Complex& s : bandRoots(twin)) {
    double best = std::numeric_limits<double>::infinity();
    for (const Complex& z : bandRoots(base)) best = std::min(best, std::abs(z - s) / std::abs(s));
    worst = std::max(worst, best);
  }
  EXPECT_GT(worst, 10.0 * kFastVsExact);
}

// The fit of the measured R is defined off the axis, so the naming continuation walks on it
// (docs/pogo.md, "The fit as a guide"): each band root of the measured model continues from
// the same kind of uncoupled mode, at the same place, as the exact analysis of the analytic
// twin names it.
TEST(MeasuredElement, RootsAreNamedAsTheAnalyticTwinsRootsAre) {
  constexpr double kSameOrigin = 1e-2;  // the fast method's accuracy on the table
  const Models m = writeModels("pogo_measured_names");
  const PogoResult exact = analyzeFile(m.analytic, Method::kExact);
  const PogoResult fast = analyzeFile(m.measured, Method::kFast);
  int named = 0;
  for (const Root& reference : exact.roots) {
    if (reference.kind != RootKind::kBand || reference.origin.empty()) continue;
    const Root* match = nullptr;
    for (const Root& r : fast.roots)
      if (r.kind == RootKind::kBand &&
          (!match || std::abs(r.s - reference.s) < std::abs(match->s - reference.s)))
        match = &r;
    ASSERT_NE(match, nullptr);
    ASSERT_FALSE(match->origin.empty()) << "root " << match->s << " of the measured model";
    EXPECT_EQ(match->feed_origin, reference.feed_origin)
        << match->origin << " vs " << reference.origin;
    EXPECT_LE(std::abs(match->origin_s - reference.origin_s),
              kSameOrigin * std::abs(reference.origin_s))
        << match->origin << " vs " << reference.origin;
    ++named;
  }
  EXPECT_GE(named, 4);
}

TEST(MeasuredElement, CliRefusesMethodsThatNeedROffTheAxis) {
  const Models m = writeModels("pogo_measured_cli");
  for (const std::string method : {"exact", "direct"}) {
    const auto run = lvstab::testing::runLvstab({"pogo", m.measured.string(), "--method", method});
    EXPECT_EQ(run.exit_code, 1) << method << ": " << run.err;
    EXPECT_NE(run.err.find("measured element"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("only --method fast can use it, found --method " + method),
              std::string::npos)
        << run.err;
    EXPECT_NE(run.err.find(m.measured.string()), std::string::npos) << run.err;
  }
  const auto fast = lvstab::testing::runLvstab({"pogo", m.measured.string(), "--method", "fast"});
  EXPECT_EQ(fast.exit_code, 0) << fast.err;
  EXPECT_NE(fast.out.find("VERDICT: POGO"), std::string::npos) << fast.out;
}

}  // namespace
}  // namespace lvstab::pogo
