#include "lvstab/report/pogo_json.h"

#include "lvstab/report/json.h"

namespace lvstab::report {

namespace {

using nlohmann::json;

nlohmann::json rootJson(const pogo::Root& root) {
  return {{"real", root.s.real()},
          {"imag", root.s.imag()},
          {"frequency_hz", root.frequencyHz()},
          {"damping_ratio", root.dampingRatio()},
          {"stable", root.stable()},
          {"growing", root.growing()},
          {"residual", root.residual},
          {"kind", pogo::toString(root.kind)},
          {"in_band", root.kind == pogo::RootKind::kBand},
          {"dominated_by", root.dominatedBy()},
          {"structure_share", root.structure_share},
          {"origin", root.origin},
          {"origin_kind", root.origin.empty() ? "" : (root.feed_origin ? "feed" : "structure")},
          {"origin_s", {root.origin_s.real(), root.origin_s.imag()}},
          {"converged", root.converged}};
}

}  // namespace

nlohmann::json pogoResultJson(const pogo::PogoResult& r) {
  json j;
  j["method"] = pogo::toString(r.options.method);
  j["band_hz"] = {r.options.band.fmin_hz, r.options.band.fmax_hz};
  j["stable"] = r.stable;
  j["band_stable"] = r.band_stable;
  j["near_zero_radius_rad_s"] = r.options.band.nearZeroRadius();
  j["status"] = pogo::toString(r.status);
  j["message"] = r.message;
  j["outcome"] = statusJson(r.outcome());
  json ev = json::array();
  for (const pogo::Root& root : r.roots) ev.push_back(rootJson(root));
  j["eigenvalues"] = ev;
  json timing = json::object();
  if (r.fast) timing["fast"] = r.fast_seconds;
  if (r.exact) timing["exact"] = r.exact_seconds;
  if (r.direct) timing["direct"] = r.direct_seconds;
  j["timing_s"] = timing;
  if (r.fast) {
    j["fit"] = {{"order", r.fast->fit_order},
                {"relative_rms_error", r.fast->fit_error},
                {"samples", r.fast->fit_samples},
                {"coupled_dofs", r.fast->augmented_dofs}};
  }
  if (r.exact) {
    const pogo::Completeness& c = r.exact->completeness;
    j["completeness"] = {{"status", pogo::toString(c.status)},
                         {"winding", c.winding},
                         {"poles_inside", c.poles_inside},
                         {"count", c.count},
                         {"found", c.found},
                         {"recovered", c.recovered},
                         {"region_re_rad_s", {c.region_re_min, c.region_re_max}},
                         {"region_im_rad_s", {c.region_im_min, c.region_im_max}}};
    j["max_band_residual"] = r.exact->max_band_residual;
  }
  if (r.fast && r.exact) j["max_fast_vs_exact"] = r.max_fast_vs_exact;
  if (!r.comparison.empty()) {
    json cmp = json::array();
    for (const pogo::Comparison& c : r.comparison) {
      json e = {{"exact", complexToJson(c.exact)},
                {"fast", complexToJson(c.fast)},
                {"fast_vs_exact", c.fast_vs_exact}};
      e["direct"] = c.direct ? complexToJson(*c.direct) : json(nullptr);
      cmp.push_back(e);
    }
    j["comparison"] = cmp;
    j["direct_found"] = static_cast<int>(r.comparison.size()) - r.direct_missed;
    j["direct_missed"] = r.direct_missed;
  }
  return j;
}

nlohmann::json lumpingJson(const std::vector<propulsion::LumpingCheck>& checks) {
  nlohmann::json out = nlohmann::json::array();
  for (const propulsion::LumpingCheck& c : checks) {
    out.push_back({{"feedline_index", c.index},
                   {"segments", c.segments},
                   {"segments_per_wavelength", c.segments_per_wavelength},
                   {"modes_in_band", c.modes_in_band},
                   {"worst_mode_difference", c.worst_difference},
                   {"required_segments", c.required_segments},
                   {"warning", !c.ok()}});
  }
  return out;
}

nlohmann::json vehicleAnalysisJson(const pogo::VehicleAnalysis& analysis) {
  nlohmann::json j = pogoResultJson(analysis.result);
  j["lumping"] = lumpingJson(analysis.lumping);
  const pogo::ReductionReport& red = analysis.reduction;
  nlohmann::json reduction = {{"reduced", red.reduced}, {"structure_dofs", red.full_dofs}};
  if (red.reduced) {
    reduction["automatic"] = red.automatic;
    reduction["cutoff_hz"] = red.cutoff_hz;
    reduction["interior_modes"] = red.interior_modes;
    reduction["check_interior_modes"] = red.check_interior_modes;
    reduction["effect"] = red.estimated() ? nlohmann::json(red.effect) : nlohmann::json();
  }
  j["reduction"] = reduction;
  return j;
}

}  // namespace lvstab::report
