#include "lvstab/view/flight_figures.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <fmt/format.h>

namespace lvstab::view {

using nlohmann::json;

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kNyquistHalfWidth = 2.0;  ///< the Nyquist plot shows |Re L + 1|, |Im L| <= this

struct LoopCurves {
  std::vector<double> omega, gain_db, phase_deg, re, im;
};

/// The loop's samples, phase unwrapped along frequency.
LoopCurves loopCurves(const flight::LoopAnalysis& a) {
  LoopCurves c;
  double previous = 0.0;
  for (const flight::FrequencyPoint& p : a.frequency_response) {
    const double mag = std::abs(p.L);
    if (!(mag > 0.0) || !std::isfinite(mag)) continue;
    double phase = std::arg(p.L) * kRadToDeg;
    if (!c.omega.empty()) phase += 360.0 * std::round((previous - phase) / 360.0);
    previous = phase;
    c.omega.push_back(p.omega_rad_s);
    c.gain_db.push_back(20.0 * std::log10(mag));
    c.phase_deg.push_back(phase);
    c.re.push_back(p.L.real());
    c.im.push_back(p.L.imag());
  }
  return c;
}

/// Unwrapped phase of the curve nearest to omega (for placing a margin marker on it).
double curveValueAt(const std::vector<double>& x, const std::vector<double>& y, double at) {
  const auto it = std::lower_bound(x.begin(), x.end(), at);
  const std::size_t k = it == x.end() ? x.size() - 1 : static_cast<std::size_t>(it - x.begin());
  return y[k];
}

std::string crossingText(const flight::Crossing& c) {
  const std::string who = c.mode.empty()
                              ? flight::marginKindName(c.kind)
                              : fmt::format("{} {}", flight::marginKindName(c.kind), c.mode);
  return c.gain_crossing ? fmt::format("{}: phase margin {:.2f} deg at {:.4g} rad/s", who,
                                       c.phase_deg, c.omega_rad_s)
                         : fmt::format("{}: gain margin {:.2f} dB at {:.4g} rad/s", who, c.gain_db,
                                       c.omega_rad_s);
}

/// Margin markers: phase crossings on the gain curve (at -GM dB), gain crossings on the
/// phase curve (at the unwrapped phase of the curve there, PM from the nearest -180 + 360 k).
void marginMarkers(const flight::LoopAnalysis& a, const LoopCurves& c, json& gain_marks,
                   json& phase_marks) {
  std::vector<double> gx, gy, px, py;
  std::vector<std::string> gt, pt;
  for (const flight::Crossing& x : a.crossings) {
    if (x.gain_crossing) {
      px.push_back(x.omega_rad_s);
      py.push_back(curveValueAt(c.omega, c.phase_deg, x.omega_rad_s));
      pt.push_back(crossingText(x));
    } else {
      gx.push_back(x.omega_rad_s);
      gy.push_back(-x.gain_db);
      gt.push_back(crossingText(x));
    }
  }
  gain_marks = markerTrace("gain margins (phase crossings)", gx, gy, gt);
  phase_marks = markerTrace("phase margins (gain crossings)", px, py, pt);
}

Figure bode(const flight::LoopAnalysis& a, const LoopCurves& c) {
  json gain_marks, phase_marks;
  marginMarkers(a, c, gain_marks, phase_marks);
  gain_marks["yaxis"] = "y";
  phase_marks["yaxis"] = "y2";
  json g = lineTrace("gain (dB)", c.omega, c.gain_db);
  json p = lineTrace("phase (deg)", c.omega, c.phase_deg);
  p["yaxis"] = "y2";
  Figure fig;
  fig.id = "flight-bode";
  fig.title = "Bode plot of the loop broken at the actuator";
  fig.caption =
      "L(j omega) with the exact actuator delay; phase unwrapped along frequency. Markers: every "
      "gain and phase crossing, with its margin (hover).";
  fig.traces = json::array({g, p, gain_marks, phase_marks});
  fig.layout = {
      {"xaxis",
       {{"type", "log"},
        {"exponentformat", "power"},
        {"title", {{"text", "omega (rad/s)"}}},
        {"anchor", "y2"}}},
      {"yaxis", {{"domain", json::array({0.52, 1.0})}, {"title", {{"text", "gain (dB)"}}}}},
      {"yaxis2", {{"domain", json::array({0.0, 0.46})}, {"title", {{"text", "phase (deg)"}}}}},
      {"legend", {{"orientation", "h"}, {"y", 1.12}}}};
  return fig;
}

Figure nichols(const flight::LoopAnalysis& a, const LoopCurves& c) {
  std::vector<double> mx, my;
  std::vector<std::string> mt;
  for (const flight::Crossing& x : a.crossings) {
    mx.push_back(curveValueAt(c.omega, c.phase_deg, x.omega_rad_s));
    my.push_back(x.gain_crossing ? 0.0 : -x.gain_db);
    mt.push_back(crossingText(x));
  }
  double lo = 0.0, hi = 0.0;
  if (!c.phase_deg.empty()) {
    lo = *std::min_element(c.phase_deg.begin(), c.phase_deg.end());
    hi = *std::max_element(c.phase_deg.begin(), c.phase_deg.end());
  }
  std::vector<double> cx, cy;
  for (double k = std::ceil((lo + 180.0) / 360.0); - 180.0 + 360.0 * k <= hi; k += 1.0) {
    cx.push_back(-180.0 + 360.0 * k);
    cy.push_back(0.0);
  }
  json critical = markerTrace("critical points (-180 + 360 k deg, 0 dB)", cx, cy, {});
  critical["marker"] = {{"symbol", "x"}, {"size", 10}, {"color", "red"}};
  Figure fig;
  fig.id = "flight-nichols";
  fig.title = "Nichols plot of the loop broken at the actuator";
  fig.caption = "Gain against unwrapped phase; the margins at the crossings (hover).";
  fig.traces = json::array({lineTrace("L(j omega)", c.phase_deg, c.gain_db),
                            markerTrace("crossings", mx, my, mt), critical});
  fig.layout = {{"xaxis", {{"title", {{"text", "phase (deg)"}}}}},
                {"yaxis", {{"title", {{"text", "gain (dB)"}}}}}};
  return fig;
}

Figure nyquist(const LoopCurves& c) {
  std::vector<double> re, im;
  for (std::size_t k = 0; k < c.re.size(); ++k) {
    if (std::abs(c.re[k] + 1.0) <= kNyquistHalfWidth && std::abs(c.im[k]) <= kNyquistHalfWidth) {
      re.push_back(c.re[k]);
      im.push_back(c.im[k]);
    }
  }
  json critical = markerTrace("-1", {-1.0}, {0.0}, {});
  critical["marker"] = {{"symbol", "x"}, {"size", 12}, {"color", "red"}};
  Figure fig;
  fig.id = "flight-nyquist";
  fig.title = "Nyquist plot near -1";
  fig.caption = fmt::format(
      "L(j omega) for omega > 0, the samples within {} of -1 (the mirror branch omega < 0 is its "
      "conjugate).",
      kNyquistHalfWidth);
  json curve = markerTrace("L(j omega)", re, im, {});
  curve["mode"] = "lines+markers";
  curve["marker"] = {{"size", 3}};
  fig.traces = json::array({curve, critical});
  fig.layout = {{"xaxis",
                 {{"title", {{"text", "Re L"}}},
                  {"range", json::array({-1.0 - kNyquistHalfWidth, -1.0 + kNyquistHalfWidth})}}},
                {"yaxis",
                 {{"title", {{"text", "Im L"}}},
                  {"range", json::array({-kNyquistHalfWidth, kNyquistHalfWidth})},
                  {"scaleanchor", "x"}}}};
  return fig;
}

json poleTrace(const std::string& name, const std::vector<flight::Pole>& poles) {
  std::vector<double> re, im;
  std::vector<std::string> text;
  for (const flight::Pole& p : poles) {
    re.push_back(p.s.real());
    im.push_back(p.s.imag());
    text.push_back(fmt::format("{}: s = {:.5g} {:+.5g}j, omega {:.4g} rad/s, damping {:.4g}",
                               p.dominant, p.s.real(), p.s.imag(), p.omega_rad_s, p.damping));
  }
  return markerTrace(name, re, im, text);
}

Figure poleMap(const flight::LoopAnalysis& a) {
  Figure fig;
  fig.id = "flight-poles";
  fig.title = "Open-loop (airframe) and closed-loop poles";
  fig.caption =
      "Closed loop with the actuator, the Pade delay and the filters; hover for the "
      "dominant coordinate.";
  json open = poleTrace("open-loop (airframe)", a.airframe_poles);
  open["marker"] = {{"symbol", "x"}};
  fig.traces = json::array({open, poleTrace("closed loop", a.closed_loop_poles)});
  fig.layout = {{"xaxis", {{"title", {{"text", "Re s (1/s)"}}}}},
                {"yaxis", {{"title", {{"text", "Im s (rad/s)"}}}}}};
  return fig;
}

Figure responseFigure(const flight::TimeResponse& r) {
  const Eigen::Index n = r.samples.rows();
  const Eigen::Index stride =
      std::max<Eigen::Index>(1, (n + kMaxResponsePoints - 1) / kMaxResponsePoints);
  std::vector<double> t;
  for (Eigen::Index k = 0; k < n; k += stride) t.push_back(r.samples(k, 0));
  Figure fig;
  fig.id = fmt::format("flight-response-{}", flight::responseInputName(r.input));
  fig.title = fmt::format("Closed-loop response: {}", flight::responseInputName(r.input));
  fig.caption = fmt::format("Every {}th sample of the simulated response (step {} s).", stride,
                            n > 1 ? r.samples(1, 0) - r.samples(0, 0) : 0.0);
  fig.traces = json::array();
  for (std::size_t col = 1; col < r.columns.size(); ++col) {
    std::vector<double> y;
    for (Eigen::Index k = 0; k < n; k += stride)
      y.push_back(r.samples(k, static_cast<Eigen::Index>(col)));
    fig.traces.push_back(lineTrace(r.columns[col], t, y));
  }
  fig.layout = {{"xaxis", {{"title", {{"text", "time (s)"}}}}},
                {"yaxis", {{"title", {{"text", "value (units in the names)"}}}}}};
  return fig;
}

json optionalSeries(const std::string& name, const std::vector<double>& t,
                    const std::vector<flight::LoopAnalysis>& sweep,
                    std::optional<double> flight::LoopAnalysis::*member, const char* yaxis) {
  std::vector<double> x, y;
  for (std::size_t k = 0; k < sweep.size(); ++k) {
    const std::optional<double>& v = sweep[k].*member;
    if (v && std::isfinite(*v)) {
      x.push_back(t[k]);
      y.push_back(*v);
    }
  }
  json trace = lineTrace(name, x, y);
  trace["mode"] = "lines+markers";
  trace["yaxis"] = yaxis;
  return trace;
}

}  // namespace

std::vector<Figure> flightFigures(const flight::LoopAnalysis& analysis,
                                  const std::vector<flight::TimeResponse>& responses) {
  const LoopCurves c = loopCurves(analysis);
  std::vector<Figure> figures = {bode(analysis, c), nichols(analysis, c), nyquist(c),
                                 poleMap(analysis)};
  for (const flight::TimeResponse& r : responses) figures.push_back(responseFigure(r));
  return figures;
}

std::vector<Figure> flightSweepFigures(const std::vector<flight::LoopAnalysis>& sweep) {
  std::vector<double> t;
  for (const flight::LoopAnalysis& a : sweep) t.push_back(a.time_s);
  Figure margins;
  margins.id = "flight-sweep-margins";
  margins.title = "Stability margins along the flight";
  margins.caption =
      "Rigid-body gain and phase margins, the aerodynamic (low-frequency) gain "
      "margin and the delay margin at each frozen time; gaps: no such crossing.";
  margins.traces = json::array(
      {optionalSeries("rigid gain margin (dB)", t, sweep,
                      &flight::LoopAnalysis::rigid_gain_margin_db, "y"),
       optionalSeries("aero gain margin (dB)", t, sweep, &flight::LoopAnalysis::aero_gain_margin_db,
                      "y"),
       optionalSeries("rigid phase margin (deg)", t, sweep,
                      &flight::LoopAnalysis::rigid_phase_margin_deg, "y2"),
       optionalSeries("delay margin (s)", t, sweep, &flight::LoopAnalysis::delay_margin_s, "y3")});
  margins.layout = {
      {"xaxis", {{"title", {{"text", "flight time (s)"}}}, {"anchor", "y3"}}},
      {"yaxis", {{"domain", json::array({0.68, 1.0})}, {"title", {{"text", "dB"}}}}},
      {"yaxis2", {{"domain", json::array({0.35, 0.63})}, {"title", {{"text", "deg"}}}}},
      {"yaxis3", {{"domain", json::array({0.0, 0.3})}, {"title", {{"text", "s"}}}}},
      {"legend", {{"orientation", "h"}, {"y", 1.12}}}};
  Figure poles;
  poles.id = "flight-sweep-poles";
  poles.title = "Closed-loop poles along the flight";
  poles.caption =
      "Damping ratio and natural frequency of every closed-loop pole with Im s >= 0 "
      "at each frozen time (hover for the dominant coordinate).";
  std::vector<double> x, zeta, omega;
  std::vector<std::string> text;
  for (const flight::LoopAnalysis& a : sweep) {
    for (const flight::Pole& p : a.closed_loop_poles) {
      if (p.s.imag() < 0.0) continue;
      x.push_back(a.time_s);
      zeta.push_back(p.damping);
      omega.push_back(p.omega_rad_s);
      text.push_back(fmt::format("t = {} s, {}: omega {:.4g} rad/s, damping {:.4g}", a.time_s,
                                 p.dominant, p.omega_rad_s, p.damping));
    }
  }
  json dz = markerTrace("damping ratio", x, zeta, text);
  json dw = markerTrace("omega (rad/s)", x, omega, text);
  dw["yaxis"] = "y2";
  poles.traces = json::array({dz, dw});
  poles.layout = {
      {"xaxis", {{"title", {{"text", "flight time (s)"}}}, {"anchor", "y2"}}},
      {"yaxis", {{"domain", json::array({0.52, 1.0})}, {"title", {{"text", "damping ratio"}}}}},
      {"yaxis2",
       {{"domain", json::array({0.0, 0.46})},
        {"type", "log"},
        {"exponentformat", "power"},
        {"title", {{"text", "omega (rad/s)"}}}}},
      {"legend", {{"orientation", "h"}, {"y", 1.12}}}};
  return {margins, poles};
}

}  // namespace lvstab::view
