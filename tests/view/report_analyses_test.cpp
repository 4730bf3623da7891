// The report's POGO sweep, per-mode margins and dispersion figures against the library's own
// numbers, obtained by a second, independent run: `lvstab pogo --sweep --json` (every drawn
// track point is the sweep's root of that mode at that time, with its margins), `lvstab pogo
// --json` (the margins of each root), `lvstab dispersion --csv --json` (each histogram bin
// recounted from the samples, the probability text from the command's numbers); and the
// coalescence and first-growth markers on the drawn tracks.
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "lvstab/pogo/sweep.h"
#include "lvstab/view/dispersion_figures.h"
#include "lvstab/view/pogo_sweep_figures.h"
#include "test_support.h"

namespace lvstab::view {
namespace {

using nlohmann::json;

/// Two runs of the same deterministic analysis: equal up to rounding of the output.
constexpr double kSameValue = 1e-12;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string readText(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Runs lvstab in `dir`: a leading "{}" of an argument stands for the directory.
void runIn(const std::filesystem::path& dir, std::vector<std::string> args, int expected_exit = 0) {
  for (std::string& a : args)
    if (a.rfind("{}", 0) == 0) a = (dir / a.substr(2)).string();
  const lvstab::testing::ProgramRun run = lvstab::testing::runLvstab(args);
  EXPECT_EQ(run.exit_code, expected_exit) << run.err;
}

json readJson(const std::filesystem::path& p) { return json::parse(readText(p)); }

std::string example(const std::string& name) {
  return lvstab::testing::sourcePath("examples/" + name).string();
}

const json* findFigure(const json& report, const std::string& id) {
  for (const json& s : report["sections"])
    for (const json& f : s["figures"])
      if (f["id"] == id) return &f;
  return nullptr;
}

const json& figure(const json& report, const std::string& id) {
  const json* f = findFigure(report, id);
  if (f == nullptr) {
    ADD_FAILURE() << "no figure " << id;
    static const json kNone = {{"traces", json::array()}};
    return kNone;
  }
  return *f;
}

void expectSame(const json& drawn, const json& reference, const std::string& what) {
  if (reference.is_null()) {
    EXPECT_TRUE(drawn.is_null()) << what << ": drawn " << drawn << ", none in the reference";
    return;
  }
  ASSERT_FALSE(drawn.is_null()) << what << ": not drawn, reference " << reference;
  const double r = reference.get<double>();
  EXPECT_NEAR(drawn.get<double>(), r, kSameValue * std::max(1.0, std::abs(r))) << what;
}

/// The root of tracked mode `id` at time t in the sweep JSON of `lvstab pogo --sweep`.
const json* sweepRoot(const json& sweep, int id, double t) {
  for (const json& step : sweep["steps"]) {
    if (step["time_s"].get<double>() != t) continue;
    for (const json& root : step["roots"])
      if (!root["mode"].is_null() && root["mode"].get<int>() == id) return &root;
  }
  return nullptr;
}

/// Mode id of a drawn trace ("3: structure mode 2 (...)").
int traceMode(const json& trace) { return std::stoi(trace["name"].get<std::string>()); }

/// A margin of a root in the pogo JSON (phase in degrees), null when not found.
json referenceMargin(const json& root, const char* which, const char* value) {
  const json& m = root["margins"];
  if (m.is_null() || !m[which]["found"].get<bool>()) return nullptr;
  const double v = m[which][value].get<double>();
  return std::string(which) == "phase" ? v * kRadToDeg : v;
}

// Every drawn track point is the root of that mode at that time in an independent run of the
// sweep (frequency, damping ratio, g*, phi*, c*); every band root of a drawn mode is drawn;
// the traces are named as the sweep names the modes.
TEST(PogoSweepReport, EveryTrackPointIsTheSweepsRootAtThatTime) {
  const std::string model = example("stage1_pogo_sweep.yaml");
  const std::filesystem::path dir = lvstab::testing::makeTempDir("report_pogo_sweep");
  runIn(dir,
        {"report", model, "--sweep", "0:30:150", "--output", "{}r.html", "--json", "{}r.json"});
  runIn(dir, {"pogo", model, "--sweep", "0:30:150", "--json", "{}s.json"});
  const json r = readJson(dir / "r.json");
  const json s = readJson(dir / "s.json");
  std::map<int, std::string> names;
  for (const json& m : s["modes"]) names[m["id"].get<int>()] = m["name"].get<std::string>();

  int drawn_points = 0;
  std::set<int> drawn_modes;
  for (const char* id : {"pogo-sweep-frequency", "pogo-sweep-damping"}) {
    const bool frequency = std::string(id) == "pogo-sweep-frequency";
    for (const json& trace : figure(r, id)["traces"]) {
      const std::string name = trace["name"];
      if (name.find(": ") == std::string::npos) continue;  // not a mode's track
      const int mode = traceMode(trace);
      EXPECT_EQ(name, fmt::format("{}: {}", mode, names[mode]));
      drawn_modes.insert(mode);
      for (std::size_t k = 0; k < trace["x"].size(); ++k) {
        const double t = trace["x"][k];
        const json* root = sweepRoot(s, mode, t);
        ASSERT_NE(root, nullptr) << "mode " << mode << " at " << t;
        expectSame(trace["y"][k], (*root)[frequency ? "frequency_hz" : "damping_ratio"],
                   fmt::format("{} mode {} at {} s", id, mode, t));
        if (frequency) ++drawn_points;
      }
    }
  }
  // Every root of a drawn mode, at every time, is drawn (once).
  int roots_of_drawn_modes = 0;
  for (const json& step : s["steps"])
    for (const json& root : step["roots"])
      if (!root["mode"].is_null() && drawn_modes.count(root["mode"].get<int>()) > 0)
        ++roots_of_drawn_modes;
  EXPECT_EQ(drawn_points, roots_of_drawn_modes);
  EXPECT_GE(drawn_modes.size(), 5u);  // the six band modes of the example (one may leave)

  // The margins of every drawn point are the root's.
  const json& margins = figure(r, "pogo-sweep-margins");
  ASSERT_EQ(margins["traces"].size() % 3, 0u);
  int margin_points = 0;
  for (std::size_t k = 0; k < margins["traces"].size(); ++k) {
    const json& trace = margins["traces"][k];
    const int mode = traceMode(trace);
    const char* which = k % 3 == 0 ? "gain" : k % 3 == 1 ? "phase" : "damping";
    const char* value = k % 3 == 0 ? "gain" : k % 3 == 1 ? "phase_rad" : "damping_factor";
    for (std::size_t i = 0; i < trace["x"].size(); ++i) {
      const double t = trace["x"][i];
      const json* root = sweepRoot(s, mode, t);
      ASSERT_NE(root, nullptr);
      expectSame(trace["y"][i], referenceMargin(*root, which, value),
                 fmt::format("{} margin of mode {} at {} s", which, mode, t));
      margin_points += trace["y"][i].is_null() ? 0 : 1;
    }
  }
  EXPECT_GT(margin_points, 0);
  // The stability boundary is zeta = 0 over the sweep.
  for (const json& trace : figure(r, "pogo-sweep-damping")["traces"]) {
    if (trace["name"] != "stability boundary (zeta = 0)") continue;
    EXPECT_EQ(trace["x"], json::array({0.0, 150.0}));
    EXPECT_EQ(trace["y"], json::array({0.0, 0.0}));
  }
}

// A model whose roots grow: each mode's first growth is marked on its own drawn track at the
// time the sweep reports, below zeta = 0.
TEST(PogoSweepReport, FirstGrowthIsMarkedOnTheGrowingTrack) {
  const std::string model = example("stage1_60s_unstable.yaml");
  const std::filesystem::path dir = lvstab::testing::makeTempDir("report_pogo_growth");
  runIn(dir, {"report", model, "--sweep", "0:1:2", "--output", "{}r.html", "--json", "{}r.json"});
  runIn(dir, {"pogo", model, "--sweep", "0:1:2", "--json", "{}s.json"}, 0);
  const json r = readJson(dir / "r.json");
  const json s = readJson(dir / "s.json");
  ASSERT_FALSE(s["first_growth_time_s"].is_null());
  std::map<int, double> first_growth;
  for (const json& m : s["modes"])
    if (!m["first_growth_time_s"].is_null())
      first_growth[m["id"].get<int>()] = m["first_growth_time_s"].get<double>();
  ASSERT_FALSE(first_growth.empty());
  const json& damping = figure(r, "pogo-sweep-damping");
  const json* marks = nullptr;
  for (const json& t : damping["traces"])
    if (t["name"] == "first growth") marks = &t;
  ASSERT_NE(marks, nullptr);
  ASSERT_EQ((*marks)["x"].size(), first_growth.size());
  for (std::size_t k = 0; k < (*marks)["x"].size(); ++k) {
    const double t = (*marks)["x"][k];
    const double zeta = (*marks)["y"][k];
    EXPECT_LT(zeta, 0.0);
    // On the track of a mode that first grows at t.
    bool on_track = false;
    for (const json& trace : damping["traces"]) {
      if (trace["name"].get<std::string>().find(": ") == std::string::npos) continue;
      const int mode = traceMode(trace);
      if (first_growth.count(mode) == 0 || first_growth[mode] != t) continue;
      for (std::size_t i = 0; i < trace["x"].size(); ++i)
        on_track = on_track || (trace["x"][i] == t && trace["y"][i] == zeta);
    }
    EXPECT_TRUE(on_track) << "first growth at " << t << " s, zeta " << zeta;
  }
  EXPECT_NE(damping["caption"].get<std::string>().find(
                fmt::format("first growing root of the sweep is at t = {} s",
                            s["first_growth_time_s"].get<double>())),
            std::string::npos);
}

/// Two structural DOFs (12 and 25 Hz) and one feed mode rising as 15 + t Hz: the feed mode
/// crosses the 25 Hz mode at t = 10 s (the case of tests/pogo/sweep_test.cpp).
pogo::CoupledProblem crossingProblem(double t) {
  constexpr double kPi = std::numbers::pi;
  const double m = 100.0, zeta = 0.01, zp = 0.05, b_share = 0.02;
  const double k0 = m * std::pow(2 * kPi * 12.0, 2);
  const double k1 = m * std::pow(2 * kPi * 25.0, 2);
  const double kc = 0.02 * k0;
  MatrixXd mm = m * MatrixXd::Identity(2, 2);
  MatrixXd kk(2, 2);
  kk << k0 + kc, -kc, -kc, k1 + kc;
  MatrixXd cc(2, 2);
  cc << 2 * zeta * std::sqrt(k0 * m), 0.0, 0.0, 2 * zeta * std::sqrt(k1 * m);
  const double wp = 2 * kPi * (15.0 + t);
  const double b = b_share * m * wp * wp;
  return pogo::CoupledProblem(mm, cc, kk, CouplingDofs{0, 0, 0}, [b, zp, wp](Complex s) {
    MatrixXcd r = MatrixXcd::Zero(4, 2);
    r(3, 0) = b * s / (s * s + 2.0 * zp * wp * s + wp * wp);
    return r;
  });
}

/// The drawn value of the trace of mode `id` at time t (NaN when not drawn).
double drawnAt(const json& fig, int id, double t) {
  for (const json& trace : fig["traces"]) {
    if (trace["name"].get<std::string>().find(": ") == std::string::npos) continue;
    if (traceMode(trace) != id) continue;
    for (std::size_t i = 0; i < trace["x"].size(); ++i)
      if (trace["x"][i].get<double>() == t) return trace["y"][i].get<double>();
  }
  return NAN;
}

// The coalescence point is drawn where the structure mode's drawn track is at the closest
// approach, and the feed mode's drawn track is within the coalescence share of it there; the
// crossing is at t = 10 s (where the uncoupled frequencies cross), within a step.
TEST(PogoSweepFigures, CoalescenceIsMarkedWhereTheDrawnTracksMeet) {
  pogo::SweepOptions so;
  so.times_s = pogo::sweepTimes(0.0, 0.5, 20.0);
  const pogo::SweepResult r = pogo::sweep(crossingProblem, pogo::PogoOptions{}, so);
  Report report;
  Section section;
  section.figures = pogoSweepFigures(r);
  report.sections.push_back(section);
  const json j = report.toJson();
  const json& fig = figure(j, "pogo-sweep-frequency");
  const json* marks = nullptr;
  for (const json& t : fig["traces"])
    if (t["name"] == "coalescence (closest approach)") marks = &t;
  ASSERT_NE(marks, nullptr);
  ASSERT_EQ((*marks)["x"].size(), r.coalescences.size());
  ASSERT_GE(r.coalescences.size(), 1u);
  for (std::size_t k = 0; k < r.coalescences.size(); ++k) {
    const pogo::Coalescence& c = r.coalescences[k];
    const double t = (*marks)["x"][k];
    const double f = (*marks)["y"][k];
    EXPECT_NEAR(t, 10.0, 0.5);
    EXPECT_EQ(f, drawnAt(fig, c.structure_mode, t));
    EXPECT_LE(std::abs(drawnAt(fig, c.feed_mode, t) - f), so.coalescence_share * f);
  }
}

// The per-root margins of the one-time report are the roots' margins of `lvstab pogo --json`.
TEST(PogoReport, MarginFigureHasEachRootsMargins) {
  const std::string model = example("stage1_60s.yaml");
  const std::filesystem::path dir = lvstab::testing::makeTempDir("report_pogo_margins");
  runIn(dir, {"report", model, "--output", "{}r.html", "--json", "{}r.json"});
  runIn(dir, {"pogo", model, "--json", "{}p.json"});
  const json r = readJson(dir / "r.json");
  const json p = readJson(dir / "p.json");
  std::vector<const json*> with_margins;
  for (const json& e : p["eigenvalues"])
    if (!e["margins"].is_null()) with_margins.push_back(&e);
  const json& fig = figure(r, "pogo-margins");
  ASSERT_EQ(fig["traces"].size(), 3u);
  const char* which[] = {"gain", "phase", "damping"};
  const char* value[] = {"gain", "phase_rad", "damping_factor"};
  int found = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const json& trace = fig["traces"][k];
    ASSERT_EQ(trace["x"].size(), with_margins.size());
    for (std::size_t i = 0; i < with_margins.size(); ++i) {
      expectSame(trace["x"][i], (*with_margins[i])["frequency_hz"], "root frequency");
      expectSame(trace["y"][i], referenceMargin(*with_margins[i], which[k], value[k]),
                 fmt::format("{} margin of root {}", which[k], i));
      found += trace["y"][i].is_null() ? 0 : 1;
    }
  }
  EXPECT_GE(found, 3);
}

/// The non-empty lines of a CSV text.
std::vector<std::string> csvRows(const std::string& text) {
  std::vector<std::string> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) rows.push_back(line);
  return rows;
}

/// The cells of a line, split at every comma (the columns read here hold none).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> c;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) c.push_back(cell);
  return c;
}

double numberOrNan(const std::string& cell) {
  try {
    std::size_t used = 0;
    const double v = std::stod(cell, &used);
    return used == cell.size() ? v : NAN;
  } catch (const std::exception&) {
    return NAN;
  }
}

// The histograms recounted from the samples of an independent `lvstab dispersion` run (same
// seed): each bin holds the samples whose value lies in it, the counts sum to the usable
// samples; the probability text is the command's probability and Clopper-Pearson interval.
TEST(DispersionReport, HistogramsAndProbabilityAreTheDispersions) {
  const std::string model = example("stage1_60s.yaml");
  const std::string dispersions = example("stage1_60s_dispersions.yaml");
  const std::filesystem::path dir = lvstab::testing::makeTempDir("report_dispersion");
  runIn(dir, {"report", model, "--dispersions", dispersions, "--samples", "16", "--seed", "5",
              "--output", "{}r.html", "--json", "{}r.json"});
  runIn(dir, {"dispersion", model, "--dispersions", dispersions, "--samples", "16", "--seed", "5",
              "--margins", "band", "--csv", "{}d.csv", "--json", "{}d.json"});
  const json r = readJson(dir / "r.json");
  const json d = readJson(dir / "d.json");
  const std::vector<std::string> rows = csvRows(readText(dir / "d.csv"));
  const std::vector<std::string> header = cells(rows.front());
  const auto column = [&](const std::string& name) {
    std::vector<double> v;
    std::size_t c = 0;
    while (c < header.size() && header[c].rfind(name, 0) != 0) ++c;
    EXPECT_LT(c, header.size()) << name;
    for (std::size_t i = 1; i < rows.size(); ++i) {
      const std::vector<std::string> row = cells(rows[i]);
      v.push_back(row[1] == "ok" && c < row.size() ? numberOrNan(row[c]) : NAN);
    }
    return v;
  };
  // The probability text.
  const json* section = nullptr;
  for (const json& s : r["sections"])
    if (s["title"].get<std::string>().rfind("Dispersion", 0) == 0) section = &s;
  ASSERT_NE(section, nullptr);
  const long analysed = d["samples"].get<long>() - d["failed"].get<long>();
  const std::string expected =
      fmt::format("P(growing root) = {:.5f}  95% Clopper-Pearson [{:.5f}, {:.5f}]  ({} of {})",
                  d["probability_growing"].get<double>(), d["clopper_pearson_95"][0].get<double>(),
                  d["clopper_pearson_95"][1].get<double>(), d["growing"].get<long>(), analysed);
  EXPECT_NE((*section)["text"].get<std::string>().find(expected), std::string::npos)
      << (*section)["text"] << "\nexpected: " << expected;

  const auto check = [&](const std::string& id, const std::vector<double>& values) {
    const json& bars = figure(r, id)["traces"][0];
    const double half = 0.5 * bars["width"].get<double>();
    long sum = 0, usable = 0;
    for (const double v : values) usable += std::isfinite(v) ? 1 : 0;
    for (std::size_t b = 0; b < bars["x"].size(); ++b) {
      const double lo = bars["x"][b].get<double>() - half;
      const double hi = bars["x"][b].get<double>() + half;
      const bool last = b + 1 == bars["x"].size();
      long n = 0;
      for (const double v : values) {
        const double slack = kSameValue * std::max(1.0, std::abs(v));
        n += std::isfinite(v) && v >= lo - slack && (v < hi - slack || (last && v <= hi + slack));
      }
      EXPECT_EQ(bars["y"][b].get<long>(), n) << id << " bin " << b << " [" << lo << ", " << hi;
      sum += bars["y"][b].get<long>();
    }
    EXPECT_EQ(sum, usable) << id;
    EXPECT_GT(usable, 0) << id;
  };
  const std::size_t roots = d["roots"].size();
  ASSERT_GE(roots, 4u);
  for (std::size_t k = 1; k <= roots; ++k)
    check(fmt::format("dispersion-damping-{}", k), column(fmt::format("root_{}_damping_ratio", k)));
  check("dispersion-min-damping", column("min_damping_ratio"));
  // The gain margins: log10 g* of the CSV's found values, one figure per root with any.
  int gain_figures = 0;
  for (std::size_t k = 1; k <= roots; ++k) {
    std::vector<double> g = column(fmt::format("root_{}_gain_margin", k));
    for (double& v : g) v = std::log10(v);  // NaN (not found) stays NaN
    const long found = d["roots"][k - 1]["margin_outcomes"]["gain"]["found"].get<long>();
    const std::string id = fmt::format("dispersion-gain-margin-{}", k);
    bool present = false;
    for (const json& s : r["sections"])
      for (const json& f : s["figures"]) present = present || f["id"] == id;
    EXPECT_EQ(present, found > 0) << id;
    if (present) {
      check(id, g);
      ++gain_figures;
    }
  }
  EXPECT_GT(gain_figures, 0);
  // The usable samples of the least damping are the analysed ones.
  long min_sum = 0;
  for (const json& c : figure(r, "dispersion-min-damping")["traces"][0]["y"])
    min_sum += c.get<long>();
  EXPECT_EQ(min_sum, analysed);
}

TEST(DispersionFigures, HistogramBinsCoverTheValuesAndCountEachOnce) {
  const Histogram h = histogram({0.1, 0.2, 0.2, NAN, 0.35, 0.5});
  ASSERT_EQ(h.counts.size(), static_cast<std::size_t>(kMinHistogramBins));
  EXPECT_DOUBLE_EQ(h.edges.front(), 0.1);
  EXPECT_DOUBLE_EQ(h.edges.back(), 0.5);
  long sum = 0;
  for (const long c : h.counts) sum += c;
  EXPECT_EQ(sum, 5);
  EXPECT_EQ(h.counts.back(), 1);  // the maximum is in the last bin
  const Histogram same = histogram({2.0, 2.0, 2.0});
  ASSERT_FALSE(same.counts.empty());
  EXPECT_LT(same.edges.front(), 2.0);
  EXPECT_GT(same.edges.back(), 2.0);
  EXPECT_TRUE(histogram({NAN}).counts.empty());
}

// A model with a POGO part and a flight section gets both analyses: at one time, and with
// --sweep the POGO sweep and the flight sweep over the same times.
TEST(ReportCommand, AModelWithBothPartsGetsBothAnalyses) {
  const std::filesystem::path dir = lvstab::testing::makeTempDir("report_both");
  const std::string flight = readText(example("flight_slosh_engine_frozen.yaml"));
  const std::filesystem::path model = lvstab::testing::writeTextFile(
      dir / "both.yaml",
      readText(example("stage1_60s.yaml")) + flight.substr(flight.find("\nflight:") + 1));
  runIn(dir, {"report", model.string(), "--output", "{}r.html", "--json", "{}r.json"});
  runIn(dir, {"report", model.string(), "--sweep", "0:10:20", "--output", "{}s.html", "--json",
              "{}s.json"});
  const auto titles = [](const json& r) {
    std::vector<std::string> t;
    for (const json& s : r["sections"]) t.push_back(s["title"].get<std::string>().substr(0, 12));
    return t;
  };
  EXPECT_EQ(titles(readJson(dir / "r.json")),
            (std::vector<std::string>{"POGO: 1.00 -", "Flight: pitc"}));
  const json sweep = readJson(dir / "s.json");
  EXPECT_EQ(titles(sweep), (std::vector<std::string>{"POGO sweep: ", "Flight: pitc"}));
  EXPECT_NE(findFigure(sweep, "pogo-sweep-damping"), nullptr);
  EXPECT_NE(findFigure(sweep, "flight-sweep-margins"), nullptr);
}

TEST(ReportCommand, SamplesNeedADispersionsSection) {
  const lvstab::testing::ProgramRun run = lvstab::testing::runLvstab(
      {"report", example("stage1_60s.yaml"), "--samples", "4", "--output",
       (lvstab::testing::makeTempDir("report_no_disp") / "r.html").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("dispersions: expected a section"), std::string::npos) << run.err;
}

TEST(ReportCommand, AScheduledModelNeedsATime) {
  const lvstab::testing::ProgramRun run = lvstab::testing::runLvstab(
      {"report", example("stage1_pogo_sweep.yaml"), "--output",
       (lvstab::testing::makeTempDir("report_no_time") / "r.html").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("give --time T or --sweep T0:DT:T1"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace lvstab::view
