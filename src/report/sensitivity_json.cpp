#include "lvstab/report/sensitivity_json.h"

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

}  // namespace lvstab::report
