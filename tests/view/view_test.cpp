// The HTML report: a self-contained page (no external reference, data escaped), and figures
// that show what the analyses found: the margins on the loop's own curves, the band roots on
// the peaks of |det T|^-1, the exact R under the fitted one.
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lvstab/view/html.h"
#include "lvstab/view/report.h"
#include "test_support.h"

namespace lvstab::view {
namespace {

using nlohmann::json;

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(HtmlPage, IsSelfContainedAndEscapesItsData) {
  Report r;
  r.title = "a </script><b>title";
  Section s;
  s.title = "section";
  s.text = "text </script> with a closing tag";
  Figure f;
  f.id = "fig";
  f.title = "figure";
  f.traces = json::array({lineTrace("t", {1.0, 2.0}, {3.0, 4.0})});
  s.figures.push_back(f);
  r.sections.push_back(s);
  const std::string page = renderHtml(r);
  EXPECT_NE(page.find("Content-Security-Policy\" content=\"default-src 'none'"), std::string::npos);
  EXPECT_EQ(page.find("<script src"), std::string::npos);
  EXPECT_EQ(page.find("<link"), std::string::npos);
  EXPECT_EQ(page.find("a </script><b>"), std::string::npos);
  EXPECT_NE(page.find("text <\\/script> with"), std::string::npos);
  EXPECT_NE(page.find(plottingLibrary()), std::string::npos);
  EXPECT_NE(page.find("MIT License"), std::string::npos);  // the library's licence, inlined
}

json runReport(const std::vector<std::string>& extra, const std::string& tag) {
  const std::filesystem::path dir = lvstab::testing::makeTempDir(tag);
  std::vector<std::string> args = extra;
  args.insert(args.end(),
              {"--output", (dir / "r.html").string(), "--json", (dir / "r.json").string()});
  const lvstab::testing::ProgramRun run = lvstab::testing::runLvstab(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return json::parse(readText(dir / "r.json"));
}

const json& figure(const json& report, const std::string& id) {
  for (const json& s : report["sections"])
    for (const json& f : s["figures"])
      if (f["id"] == id) return f;
  ADD_FAILURE() << "no figure " << id;
  static const json kNone = json::object();
  return kNone;
}

double interpolate(const json& x, const json& y, double at) {
  for (std::size_t k = 1; k < x.size(); ++k) {
    const double x0 = x[k - 1], x1 = x[k];
    if (at >= x0 && at <= x1) {
      const double t = (at - x0) / (x1 - x0);
      return static_cast<double>(y[k - 1]) * (1 - t) + static_cast<double>(y[k]) * t;
    }
  }
  return NAN;
}

// Each phase margin sits where the drawn gain curve crosses 0 dB; each gain margin where the
// drawn phase is -180 deg (mod 360) and the drawn gain is -GM.
TEST(FlightFigures, MarginsLieOnTheLoopsOwnCurves) {
  const json r =
      runReport({"report", lvstab::testing::sourcePath("examples/greensite_lv.yaml").string(),
                 "--time", "70"},
                "view_flight");
  const json& bode = figure(r, "flight-bode");
  const json& gain = bode["traces"][0];
  const json& phase = bode["traces"][1];
  constexpr double kGainToleranceDb = 0.5;  // the samples are 3000 log-spaced points
  constexpr double kPhaseToleranceDeg = 2.0;
  const json& gm = bode["traces"][2];
  const json& pm = bode["traces"][3];
  ASSERT_GT(pm["x"].size(), 0u);
  ASSERT_GT(gm["x"].size(), 0u);
  for (std::size_t k = 0; k < pm["x"].size(); ++k) {
    EXPECT_NEAR(interpolate(gain["x"], gain["y"], pm["x"][k]), 0.0, kGainToleranceDb);
  }
  for (std::size_t k = 0; k < gm["x"].size(); ++k) {
    const double w = gm["x"][k];
    const double p = interpolate(phase["x"], phase["y"], w);
    EXPECT_NEAR(std::remainder(p + 180.0, 360.0), 0.0, kPhaseToleranceDeg) << "at " << w;
    EXPECT_NEAR(interpolate(gain["x"], gain["y"], w), static_cast<double>(gm["y"][k]),
                kGainToleranceDb);
  }
}

// Every lightly damped band root is a peak of |det T|^-1 on the drawn grid: the largest value
// of the grid column nearest to Re s lies within two grid steps of Im s.
TEST(PogoFigures, BandRootsAreThePeaksOfTheDeterminantMap) {
  const json r = runReport(
      {"report", lvstab::testing::sourcePath("examples/stage1_60s.yaml").string()}, "view_pogo");
  const json& map = figure(r, "pogo-det-map");
  const json& heat = map["traces"][0];
  const json& roots = map["traces"][2];
  const json& re = heat["x"];
  const json& im = heat["y"];
  const double d_im = static_cast<double>(im[1]) - static_cast<double>(im[0]);
  ASSERT_GT(roots["x"].size(), 0u);
  constexpr double kLightDamping = 0.05;
  int checked = 0;
  for (std::size_t k = 0; k < roots["x"].size(); ++k) {
    const double sr = roots["x"][k], si = roots["y"][k];
    if (-sr / std::hypot(sr, si) > kLightDamping) continue;
    std::size_t col = 0;
    for (std::size_t c = 1; c < re.size(); ++c)
      if (std::abs(static_cast<double>(re[c]) - sr) < std::abs(static_cast<double>(re[col]) - sr))
        col = c;
    // The largest value within +-6 rows of the root's row is within 2 rows of it.
    std::size_t row = 0;
    for (std::size_t i = 1; i < im.size(); ++i)
      if (std::abs(static_cast<double>(im[i]) - si) < std::abs(static_cast<double>(im[row]) - si))
        row = i;
    std::size_t best = row;
    for (std::size_t i = row >= 6 ? row - 6 : 0; i < std::min(im.size(), row + 7); ++i)
      if (static_cast<double>(heat["z"][i][col]) > static_cast<double>(heat["z"][best][col]))
        best = i;
    EXPECT_LE(std::abs(static_cast<double>(im[best]) - si), 2.0 * d_im)
        << "root " << sr << " + " << si << "j";
    ++checked;
  }
  EXPECT_GE(checked, 4);
  // The fitted R lies on the exact R: the drawn error stays at the fit's reported level.
  for (int i = 1; i <= 4; ++i) {
    for (int j = 1; j <= 2; ++j) {
      const json& f = figure(r, "pogo-impedance-" + std::to_string(i) + std::to_string(j));
      double worst = 0.0;
      for (const json& e : f["traces"][4]["y"]) worst = std::max(worst, static_cast<double>(e));
      EXPECT_LT(worst, 1e-6) << "entry " << i << j;
    }
  }
}

TEST(FlightFigures, SweepHasOnePointPerTimeAndMargin) {
  const json r =
      runReport({"report", lvstab::testing::sourcePath("examples/greensite_lv.yaml").string(),
                 "--sweep", "0:10:150"},
                "view_sweep");
  const json& margins = figure(r, "flight-sweep-margins");
  ASSERT_EQ(margins["traces"].size(), 4u);
  for (const json& t : margins["traces"]) {
    EXPECT_LE(t["x"].size(), 16u);
    EXPECT_EQ(t["x"].size(), t["y"].size());
  }
  EXPECT_EQ(margins["traces"][2]["x"].size(), 16u);  // a rigid phase margin at every time
}

}  // namespace
}  // namespace lvstab::view
