#include "lvstab/report/sensitivity_text.h"

#include <iterator>

#include <fmt/format.h>

#include "lvstab/report/text.h"

namespace lvstab::report {

namespace {

using uncertainty::ParameterSensitivity;
using uncertainty::RootSensitivities;

void appendRoot(std::string& out, const RootSensitivities& rs, std::size_t rows) {
  auto to = std::back_inserter(out);
  fmt::format_to(to, "root {:.3f} Hz, damping ratio {:.5f} (s = {:.4f} {:+.4f}j)\n",
                 rs.root.frequencyHz(), rs.root.dampingRatio(), rs.root.s.real(), rs.root.s.imag());
  fmt::format_to(to, "  {:<48} {:>12} {:>13} {:>13} {:>13}\n", "parameter", "value", "p dzeta/dp",
                 "p df/dp [Hz]", "dzeta/dp");
  std::size_t shown = 0;
  for (std::size_t k : rs.ranking()) {
    if (shown++ == rows) break;
    const ParameterSensitivity& p = rs.parameters[k];
    if (!p.ok) {
      fmt::format_to(to, "  {:<48} {:>12}  (not differentiable: {})\n", p.path,
                     formatNumber(p.value), p.message);
      continue;
    }
    fmt::format_to(to, "  {:<48} {:>12} {:>13.4e} {:>13.4e} {:>13.4e}\n", p.path,
                   formatNumber(p.value), p.normalized, p.value * p.dfreq_dp, p.dzeta_dp);
  }
}

void appendMargins(std::string& out, const uncertainty::FlightSensitivityResult& r) {
  auto to = std::back_inserter(out);
  fmt::format_to(to, "  {:<44} {:>12}\n", "p dM/dp  (margin M)", "M");
  for (const uncertainty::FlightMarginSensitivity& m : r.margins) {
    fmt::format_to(to, "  {:<44} {:>12}\n", m.name, formatNumber(m.value));
    for (std::size_t j = 0; j < r.paths.size(); ++j) {
      if (!r.failures[j].empty()) {
        fmt::format_to(to, "    {:<42} (not differentiable: {})\n", r.paths[j], r.failures[j]);
        continue;
      }
      fmt::format_to(to, "    {:<42} {:>12.4e}\n", r.paths[j], r.values[j] * m.d_dp[j]);
    }
  }
}

void appendPoles(std::string& out, const uncertainty::FlightSensitivityResult& r) {
  auto to = std::back_inserter(out);
  fmt::format_to(to, "closed-loop poles: p dzeta/dp\n");
  for (const uncertainty::FlightPoleSensitivity& p : r.poles) {
    fmt::format_to(to, "  s = {:.4f} {:+.4f}j\n", p.pole.real(), p.pole.imag());
    for (std::size_t j = 0; j < r.paths.size(); ++j) {
      if (r.failures[j].empty()) {
        fmt::format_to(to, "    {:<42} {:>12.4e}\n", r.paths[j], r.values[j] * p.dzeta_dp[j]);
      }
    }
  }
}

}  // namespace

std::string sensitivityText(const uncertainty::SensitivityResult& result, std::size_t rows) {
  std::string out;
  for (const RootSensitivities& rs : result.roots) appendRoot(out, rs, rows);
  return out;
}

std::string flightSensitivityText(const uncertainty::FlightSensitivityResult& result) {
  std::string out = fmt::format("flight loop at t = {} s: closed loop {}\n", result.time_s,
                                result.closed_loop_stable ? "stable" : "UNSTABLE");
  appendMargins(out, result);
  appendPoles(out, result);
  return out;
}

}  // namespace lvstab::report
