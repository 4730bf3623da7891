#include "lvstab/view/pogo_sweep_figures.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <fmt/format.h>

namespace lvstab::view {

using nlohmann::json;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
/// The damping figure opens on the modes whose least damping ratio is below this.
constexpr double kLightDampingRatio = 0.1;
constexpr double kViewPadding = 0.1;  ///< share of the shown range added on each side
/// plotly.js's default colour sequence: a mode keeps its colour in every figure.
constexpr std::array<const char*, 10> kModeColours = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728",
                                                      "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                                      "#bcbd22", "#17becf"};

std::string modeLabel(const pogo::TrackedMode& m) {
  return m.named() ? fmt::format("{}: {}", m.id, m.name) : fmt::format("{}: unnamed", m.id);
}

const char* modeColour(const pogo::TrackedMode& m) {
  return kModeColours[static_cast<std::size_t>(m.id - 1) % kModeColours.size()];
}

/// A margin's drawn value (phi in degrees), null when not found.
json marginValue(const pogo::Margin& m) {
  if (!m.found) return nullptr;
  return m.parameter == pogo::MarginParameter::kPhase ? m.value * kRadToDeg : m.value;
}

json marginValue(const std::optional<pogo::RootMargins>& margins, pogo::MarginParameter p) {
  if (!margins) return nullptr;
  switch (p) {
    case pogo::MarginParameter::kGain:
      return marginValue(margins->gain);
    case pogo::MarginParameter::kPhase:
      return marginValue(margins->phase);
    case pogo::MarginParameter::kDamping:
      return marginValue(margins->damping);
  }
  return nullptr;
}

std::string pointText(const pogo::TrackedMode& m, const pogo::TrackPoint& p) {
  return fmt::format("mode {}, t = {} s: f = {:.5g} Hz, damping {:.4g}, {}", m.id, p.time_s,
                     p.root.frequencyHz(), p.root.dampingRatio(), pogo::toString(p.root.kind));
}

json modeTrace(const pogo::TrackedMode& m, bool frequency) {
  std::vector<double> t, v;
  std::vector<std::string> text;
  for (const pogo::TrackPoint& p : m.points) {
    t.push_back(p.time_s);
    v.push_back(frequency ? p.root.frequencyHz() : p.root.dampingRatio());
    text.push_back(pointText(m, p));
  }
  json trace = markerTrace(modeLabel(m), t, v, text);
  trace["mode"] = "lines+markers";
  trace["line"] = {{"color", modeColour(m)}};
  trace["marker"] = {{"color", modeColour(m)}, {"size", 4}};
  trace["legendgroup"] = fmt::format("mode{}", m.id);
  return trace;
}

/// The point of mode `id` at time t (nullptr when the mode has none there).
const pogo::TrackPoint* pointAt(const pogo::SweepResult& sweep, int id, double time_s) {
  const pogo::TrackedMode* m = sweep.mode(id);
  if (m == nullptr) return nullptr;
  for (const pogo::TrackPoint& p : m->points)
    if (p.time_s == time_s) return &p;
  return nullptr;
}

json coalescenceTrace(const pogo::SweepResult& sweep) {
  std::vector<double> t, f;
  std::vector<std::string> text;
  for (const pogo::Coalescence& c : sweep.coalescences) {
    // Drawn on the structure mode's (coupled) track at the closest time; the uncoupled
    // frequencies that meet are in the hover text.
    const pogo::TrackPoint* on_track = pointAt(sweep, c.structure_mode, c.closest_time_s);
    t.push_back(c.closest_time_s);
    f.push_back(on_track != nullptr ? on_track->root.frequencyHz() : c.frequency_hz);
    text.push_back(fmt::format(
        "coalescence of mode {} (feed) and mode {} (structure): {} - {} s, closest at {} s "
        "(uncoupled {:.2f}% apart at {:.4g} Hz; coupled roots {:.2f}% apart)",
        c.feed_mode, c.structure_mode, c.start_time_s, c.end_time_s, c.closest_time_s,
        100.0 * c.closest_share, c.frequency_hz, 100.0 * c.coupled_share));
  }
  json trace = markerTrace("coalescence (closest approach)", t, f, text);
  trace["marker"] = {{"symbol", "star"}, {"size", 14}, {"color", "black"}};
  return trace;
}

/// Each mode's first growth: its damping ratio at that time.
json firstGrowthTrace(const std::vector<const pogo::TrackedMode*>& modes,
                      const pogo::SweepResult& sweep) {
  std::vector<double> t, zeta;
  std::vector<std::string> text;
  for (const pogo::TrackedMode* m : modes) {
    if (!m->first_growth_time_s) continue;
    const pogo::TrackPoint* p = pointAt(sweep, m->id, *m->first_growth_time_s);
    if (p == nullptr) continue;
    t.push_back(p->time_s);
    zeta.push_back(p->root.dampingRatio());
    text.push_back(fmt::format("mode {} first grows at t = {} s", m->id, p->time_s));
  }
  json trace = markerTrace("first growth", t, zeta, text);
  trace["marker"] = {{"symbol", "x"}, {"size", 12}, {"color", "red"}};
  return trace;
}

json timeAxisLayout(const std::string& y_title) {
  return {{"xaxis", {{"title", {{"text", "flight time (s)"}}}}},
          {"yaxis", {{"title", {{"text", y_title}}}}},
          {"legend", {{"orientation", "h"}, {"y", -0.2}}}};
}

Figure frequencyFigure(const pogo::SweepResult& sweep,
                       const std::vector<const pogo::TrackedMode*>& modes) {
  Figure fig;
  fig.id = "pogo-sweep-frequency";
  fig.title = "Frequency of the tracked modes along the flight";
  fig.caption = fmt::format(
      "Im s / 2 pi of every tracked mode that is in the band, or grows, at some time (tracked by "
      "continuation in time with the null vectors of T; named by continuation to zero coupling). "
      "Stars: coalescences, a feed mode within {:.0f}% of a structure mode (at the closest "
      "approach, the structure mode's frequency); {} here.",
      100.0 * pogo::SweepOptions{}.coalescence_share, sweep.coalescences.size());
  fig.traces = json::array();
  for (const pogo::TrackedMode* m : modes) fig.traces.push_back(modeTrace(*m, true));
  fig.traces.push_back(coalescenceTrace(sweep));
  const pogo::Band& band = sweep.steps.front().result.options.band;
  const double t0 = sweep.steps.front().time_s;
  const double t1 = sweep.steps.back().time_s;
  json edge = lineTrace("band (fmin, fmax)", {}, {});
  edge["x"] = json::array({t0, t1, nullptr, t0, t1});  // two segments, a gap between
  edge["y"] = json::array({band.fmax_hz, band.fmax_hz, nullptr, band.fmin_hz, band.fmin_hz});
  edge["line"] = {{"color", "gray"}, {"dash", "dot"}};
  fig.traces.push_back(edge);
  fig.layout = timeAxisLayout("frequency (Hz)");
  return fig;
}

Figure dampingFigure(const pogo::SweepResult& sweep,
                     const std::vector<const pogo::TrackedMode*>& modes) {
  Figure fig;
  fig.id = "pogo-sweep-damping";
  fig.title = "Damping ratio of the tracked modes along the flight";
  fig.caption = fmt::format(
      "zeta = -Re s / |s| of every tracked mode; below the stability boundary zeta = 0 the mode "
      "grows. Crosses: the first time each mode grows. {}",
      sweep.first_growth_time_s ? fmt::format("The first growing root of the sweep is at t = {} s.",
                                              *sweep.first_growth_time_s)
                                : std::string("No root grows at any time of the sweep."));
  fig.traces = json::array();
  for (const pogo::TrackedMode* m : modes) fig.traces.push_back(modeTrace(*m, false));
  const double t0 = sweep.steps.front().time_s;
  const double t1 = sweep.steps.back().time_s;
  json boundary = lineTrace("stability boundary (zeta = 0)", {t0, t1}, {0.0, 0.0});
  boundary["line"] = {{"color", "red"}, {"dash", "dash"}};
  fig.traces.push_back(boundary);
  fig.traces.push_back(firstGrowthTrace(modes, sweep));
  fig.layout = timeAxisLayout("damping ratio");
  // Open on the lightly damped modes (and zeta = 0); double-click for the others.
  double lo = 0.0, hi = -1.0;
  for (const pogo::TrackedMode* m : modes) {
    if (!(m->min_damping_ratio < kLightDampingRatio)) continue;
    for (const pogo::TrackPoint& p : m->points) {
      lo = std::min(lo, p.root.dampingRatio());
      hi = std::max(hi, p.root.dampingRatio());
    }
  }
  if (hi > lo) {
    const double pad = kViewPadding * (hi - lo);
    fig.layout["yaxis"]["range"] = json::array({lo - pad, hi + pad});
    fig.caption += fmt::format(
        " The view opens on the modes whose damping ratio falls below {} (double-click to see "
        "all).",
        kLightDampingRatio);
  }
  return fig;
}

bool hasMargins(const pogo::TrackedMode& m) {
  return std::any_of(m.points.begin(), m.points.end(), [](const pogo::TrackPoint& p) {
    return p.margins &&
           (p.margins->gain.found || p.margins->phase.found || p.margins->damping.found);
  });
}

json marginTrace(const pogo::TrackedMode& m, pogo::MarginParameter p, const char* yaxis,
                 bool legend) {
  json t = json::array(), v = json::array(), text = json::array();
  for (const pogo::TrackPoint& point : m.points) {
    t.push_back(point.time_s);
    v.push_back(marginValue(point.margins, p));
    text.push_back(pointText(m, point));
  }
  json trace = {{"type", "scatter"},
                {"mode", "lines+markers"},
                {"name", modeLabel(m)},
                {"x", t},
                {"y", v},
                {"text", text},
                {"hoverinfo", "text+y"},
                {"yaxis", yaxis},
                {"legendgroup", fmt::format("mode{}", m.id)},
                {"showlegend", legend},
                {"line", {{"color", modeColour(m)}}},
                {"marker", {{"color", modeColour(m)}, {"size", 4}}}};
  return trace;
}

json marginLayout(const std::string& x_title) {
  return {{"xaxis", {{"title", {{"text", x_title}}}, {"anchor", "y3"}}},
          {"yaxis", {{"domain", json::array({0.70, 1.0})}, {"title", {{"text", "g* (1)"}}}}},
          {"yaxis2", {{"domain", json::array({0.36, 0.64})}, {"title", {{"text", "phi* (deg)"}}}}},
          {"yaxis3", {{"domain", json::array({0.0, 0.30})}, {"title", {{"text", "c* (1)"}}}}},
          {"legend", {{"orientation", "h"}, {"y", -0.2}}}};
}

constexpr const char* kMarginMeaning =
    "g*: the factor on the propulsion coupling at which the root reaches the imaginary axis; "
    "phi*: the rotation of the coupling (deg); c*: the scale of the structural damping (g* < 1, "
    "c* > 1: the root grows). Gaps: no margin found (out of the band, or no crossing within the "
    "search limits).";

Figure sweepMarginFigure(const std::vector<const pogo::TrackedMode*>& modes) {
  Figure fig;
  fig.id = "pogo-sweep-margins";
  fig.title = "Margins of the tracked modes along the flight";
  fig.caption = kMarginMeaning;
  fig.traces = json::array();
  for (const pogo::TrackedMode* m : modes) {
    if (!hasMargins(*m)) continue;
    fig.traces.push_back(marginTrace(*m, pogo::MarginParameter::kGain, "y", true));
    fig.traces.push_back(marginTrace(*m, pogo::MarginParameter::kPhase, "y2", false));
    fig.traces.push_back(marginTrace(*m, pogo::MarginParameter::kDamping, "y3", false));
  }
  fig.layout = marginLayout("flight time (s)");
  return fig;
}

std::string number(double v, int digits = 4) { return fmt::format("{:.{}g}", v, digits); }

/// The extreme found value of one margin along a mode, with its time: "value (t s)" or "-".
std::string extremeMargin(const pogo::TrackedMode& m, pogo::MarginParameter p) {
  double best = std::numeric_limits<double>::quiet_NaN();
  double at = 0.0;
  for (const pogo::TrackPoint& point : m.points) {
    const json v = marginValue(point.margins, p);
    if (v.is_null()) continue;
    const double x = v.get<double>();
    // The critical one: least g*, least |phi*|, largest c*.
    const bool better = p == pogo::MarginParameter::kGain    ? x < best
                        : p == pogo::MarginParameter::kPhase ? std::abs(x) < std::abs(best)
                                                             : x > best;
    if (std::isnan(best) || better) {
      best = x;
      at = point.time_s;
    }
  }
  return std::isnan(best) ? std::string("-") : fmt::format("{} ({} s)", number(best), at);
}

}  // namespace

std::vector<const pogo::TrackedMode*> drawnModes(const pogo::SweepResult& sweep) {
  std::vector<const pogo::TrackedMode*> modes;
  for (const pogo::TrackedMode& m : sweep.modes) {
    const bool in_band =
        std::any_of(m.points.begin(), m.points.end(),
                    [](const pogo::TrackPoint& p) { return p.root.kind == pogo::RootKind::kBand; });
    if (in_band || m.first_growth_time_s) modes.push_back(&m);
  }
  return modes;
}

std::vector<Figure> pogoSweepFigures(const pogo::SweepResult& sweep) {
  if (sweep.steps.empty()) return {};
  const std::vector<const pogo::TrackedMode*> modes = drawnModes(sweep);
  std::vector<Figure> figures = {frequencyFigure(sweep, modes), dampingFigure(sweep, modes)};
  if (std::any_of(modes.begin(), modes.end(),
                  [](const pogo::TrackedMode* m) { return hasMargins(*m); }))
    figures.push_back(sweepMarginFigure(modes));
  return figures;
}

std::vector<Table> pogoSweepTables(const pogo::SweepResult& sweep) {
  Table modes{{"mode", "continues from (coupling -> 0)", "times", "f (Hz) first - last",
               "min damping (at s)", "first growth (s)", "least g* (at s)",
               "least |phi*| deg (at s)", "largest c* (at s)", "min MAC"},
              {}};
  for (const pogo::TrackedMode* m : drawnModes(sweep)) {
    modes.rows.push_back(
        {std::to_string(m->id), m->named() ? m->name : "-", std::to_string(m->points.size()),
         fmt::format("{} - {}", number(m->points.front().root.frequencyHz()),
                     number(m->points.back().root.frequencyHz())),
         fmt::format("{} ({} s)", number(m->min_damping_ratio), m->min_damping_time_s),
         m->first_growth_time_s ? fmt::format("{}", *m->first_growth_time_s) : "-",
         extremeMargin(*m, pogo::MarginParameter::kGain),
         extremeMargin(*m, pogo::MarginParameter::kPhase),
         extremeMargin(*m, pogo::MarginParameter::kDamping), number(m->min_mac, 3)});
  }
  Table events{{"feed mode", "structure mode", "from (s)", "to (s)", "closest at (s)",
                "separation (%)", "f (Hz)"},
               {}};
  for (const pogo::Coalescence& c : sweep.coalescences) {
    events.rows.push_back({std::to_string(c.feed_mode), std::to_string(c.structure_mode),
                           fmt::format("{}", c.start_time_s), fmt::format("{}", c.end_time_s),
                           fmt::format("{}", c.closest_time_s), number(100.0 * c.closest_share, 3),
                           number(c.frequency_hz)});
  }
  return {modes, events};
}

std::string pogoSweepText(const pogo::SweepResult& sweep) {
  std::string text = sweep.briefReport() + "\n";
  text += fmt::format("coalescence: a feed mode within {:.0f}% of a structure mode; {}\n",
                      100.0 * pogo::SweepOptions{}.coalescence_share,
                      sweep.coalescences.empty()
                          ? std::string("none")
                          : fmt::format("{} event(s), see the table", sweep.coalescences.size()));
  if (sweep.status != pogo::PogoStatus::kOk && sweep.status_time_s) {
    text += fmt::format("note: status {} first at t = {} s\n", pogo::toString(sweep.status),
                        *sweep.status_time_s);
  }
  text += sweep.first_growth_time_s
              ? fmt::format("VERDICT: POGO UNSTABLE: a root first grows at t = {} s\n",
                            *sweep.first_growth_time_s)
              : std::string("VERDICT: POGO STABLE at every time (no root found grows)\n");
  return text;
}

std::optional<Figure> pogoMarginFigure(const pogo::PogoResult& result) {
  json x = json::array(), g = json::array(), phi = json::array(), c = json::array(),
       text = json::array();
  for (std::size_t k = 0; k < result.roots.size() && k < result.margins.size(); ++k) {
    const std::optional<pogo::RootMargins>& m = result.margins[k];
    if (!m) continue;
    const pogo::Root& root = result.roots[k];
    x.push_back(root.frequencyHz());
    g.push_back(marginValue(m, pogo::MarginParameter::kGain));
    phi.push_back(marginValue(m, pogo::MarginParameter::kPhase));
    c.push_back(marginValue(m, pogo::MarginParameter::kDamping));
    text.push_back(fmt::format("root {}: f = {:.5g} Hz, damping {:.4g}{}{}", k + 1,
                               root.frequencyHz(), root.dampingRatio(),
                               root.origin.empty() ? "" : ", ", root.origin));
  }
  if (x.empty()) return std::nullopt;
  Figure fig;
  fig.id = "pogo-margins";
  fig.title = "Margins of the band roots";
  fig.caption = std::string(
                    "Per root with margins (the band roots and every growing root), "
                    "against its frequency. ") +
                kMarginMeaning;
  const auto trace = [&](const char* name, const json& y, const char* axis) {
    return json{{"type", "scatter"},
                {"mode", "markers"},
                {"name", name},
                {"x", x},
                {"y", y},
                {"text", text},
                {"yaxis", axis},
                {"hoverinfo", "text+y"},
                {"marker", {{"size", 10}}}};
  };
  fig.traces =
      json::array({trace("g*", g, "y"), trace("phi* (deg)", phi, "y2"), trace("c*", c, "y3")});
  fig.layout = marginLayout("root frequency (Hz)");
  return fig;
}

Table pogoMarginTable(const pogo::PogoResult& result) {
  Table t{{"root", "f (Hz)", "damping", "g*", "f at g* (Hz)", "phi* (deg)", "f at phi* (Hz)", "c*",
           "f at c* (Hz)", "not found"},
          {}};
  for (std::size_t k = 0; k < result.roots.size() && k < result.margins.size(); ++k) {
    const std::optional<pogo::RootMargins>& m = result.margins[k];
    if (!m) continue;
    const pogo::Root& root = result.roots[k];
    std::vector<std::string> row = {std::to_string(k + 1), number(root.frequencyHz(), 5),
                                    number(root.dampingRatio())};
    std::string missing;
    for (const pogo::Margin* margin : {&m->gain, &m->phase, &m->damping}) {
      const json v = marginValue(*margin);
      row.push_back(v.is_null() ? "-" : number(v.get<double>(), 6));
      row.push_back(margin->found ? number(margin->neutral_frequency_hz, 5) : "-");
      if (!margin->found) {
        missing +=
            fmt::format("{}{}: {}", missing.empty() ? "" : "; ", pogo::toString(margin->parameter),
                        margin->message.empty() ? "not found" : margin->message);
      }
    }
    row.push_back(missing.empty() ? "-" : missing);
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace lvstab::view
