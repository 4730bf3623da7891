#include "lvstab/report/sensitivity_json.h"

#include <cmath>
#include <numbers>

namespace lvstab::report {

nlohmann::json sensitivityJson(const uncertainty::SensitivityResult& result) {
  nlohmann::json roots = nlohmann::json::array();
  for (const uncertainty::RootSensitivities& rs : result.roots) {
    nlohmann::json params = nlohmann::json::array();
    for (const uncertainty::ParameterSensitivity& p : rs.parameters) {
      nlohmann::json j = {{"path", p.path}, {"value", p.value}, {"ok", p.ok}};
      if (p.ok) {
        j["ds_dp"] = {p.ds_dp.real(), p.ds_dp.imag()};
        j["dzeta_dp"] = p.dzeta_dp;
        j["dfreq_hz_dp"] = p.dfreq_dp;
        j["normalized_zeta"] = p.normalized;
      } else {
        j["message"] = p.message;
      }
      params.push_back(j);
    }
    roots.push_back({{"s", {rs.root.s.real(), rs.root.s.imag()}},
                     {"frequency_hz", rs.root.frequencyHz()},
                     {"damping_ratio", rs.root.dampingRatio()},
                     {"parameters", params}});
  }
  return {{"stable", result.nominal.stable}, {"roots", roots}};
}

namespace {

nlohmann::json finiteOrNull(double v) { return std::isfinite(v) ? nlohmann::json(v) : nullptr; }

}  // namespace

nlohmann::json flightSensitivityJson(const uncertainty::FlightSensitivityResult& result) {
  nlohmann::json params = nlohmann::json::array();
  for (std::size_t j = 0; j < result.paths.size(); ++j) {
    nlohmann::json p = {
        {"path", result.paths[j]}, {"value", result.values[j]}, {"ok", result.failures[j].empty()}};
    if (!result.failures[j].empty()) p["message"] = result.failures[j];
    params.push_back(p);
  }
  nlohmann::json poles = nlohmann::json::array();
  for (const uncertainty::FlightPoleSensitivity& ps : result.poles) {
    nlohmann::json ds = nlohmann::json::array();
    nlohmann::json dz = nlohmann::json::array();
    for (std::size_t j = 0; j < ps.ds_dp.size(); ++j) {
      const Complex d = ps.ds_dp[j];
      ds.push_back(std::isfinite(d.real()) ? nlohmann::json{d.real(), d.imag()} : nullptr);
      dz.push_back(finiteOrNull(ps.dzeta_dp[j]));
    }
    const double m = std::abs(ps.pole);
    poles.push_back({{"s", {ps.pole.real(), ps.pole.imag()}},
                     {"frequency_hz", ps.pole.imag() / (2.0 * std::numbers::pi)},
                     {"damping_ratio", m > 0.0 ? -ps.pole.real() / m : 1.0},
                     {"ds_dp", ds},
                     {"dzeta_dp", dz}});
  }
  nlohmann::json margins = nlohmann::json::array();
  for (const uncertainty::FlightMarginSensitivity& ms : result.margins) {
    nlohmann::json d = nlohmann::json::array();
    for (double v : ms.d_dp) d.push_back(finiteOrNull(v));
    margins.push_back({{"name", ms.name}, {"value", finiteOrNull(ms.value)}, {"d_dp", d}});
  }
  return {{"time_s", result.time_s},
          {"closed_loop_stable", result.closed_loop_stable},
          {"parameters", params},
          {"poles", poles},
          {"margins", margins}};
}

}  // namespace lvstab::report
