#include "lvstab/report/pogo_json.h"

#include "lvstab/io/csv.h"
#include "lvstab/report/json.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>

#include <fmt/format.h>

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

nlohmann::json marginJson(const pogo::Margin& m, const char* value_name) {
  json j = {{"found", m.found}, {"steps", m.steps}};
  j[value_name] = m.found ? json(m.value) : json(nullptr);
  j["neutral_frequency_hz"] = m.found ? json(m.neutral_frequency_hz) : json(nullptr);
  if (!m.found) {
    j["beyond_limit"] = m.beyond_limit;
    j["message"] = m.message;
  }
  return j;
}

}  // namespace

nlohmann::json marginsJson(const std::optional<pogo::RootMargins>& margins) {
  if (!margins) return nullptr;
  return {{"gain", marginJson(margins->gain, "gain")},
          {"phase", marginJson(margins->phase, "phase_rad")},
          {"damping", marginJson(margins->damping, "damping_factor")}};
}

nlohmann::json pogoResultJson(const pogo::PogoResult& r) {
  json j;
  j["method"] = pogo::toString(r.options.method);
  j["band_hz"] = {r.options.band.fmin_hz, r.options.band.fmax_hz};
  j["stable"] = r.stable;
  j["band_stable"] = r.band_stable;
  j["near_zero_radius_rad_s"] = r.options.band.nearZeroRadius();
  j["status"] = pogo::toString(r.status);
  j["message"] = r.message;
  j["warnings"] = r.warnings;
  j["outcome"] = statusJson(r.outcome());
  json ev = json::array();
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    json e = rootJson(r.roots[i]);
    e["margins"] = marginsJson(i < r.margins.size() ? r.margins[i] : std::nullopt);
    ev.push_back(e);
  }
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
                {"coupled_dofs", r.fast->augmented_dofs},
                {"source", r.fast->continued          ? "continued"
                           : r.fast->from_state_space ? "state space"
                                                      : "fit"}};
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
  if (r.fast && r.exact && !r.fast->continued) j["max_fast_vs_exact"] = r.max_fast_vs_exact;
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
                   {"element", c.element},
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

namespace {

/// The value, or null.
nlohmann::json optionalNumber(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

nlohmann::json sweepStepJson(const pogo::SweepStep& step) {
  const pogo::PogoResult& r = step.result;
  json roots = json::array();
  for (std::size_t i = 0; i < r.roots.size(); ++i) {
    json e = rootJson(r.roots[i]);
    e["mode"] = i < step.mode_of_root.size() && step.mode_of_root[i] > 0
                    ? json(step.mode_of_root[i])
                    : json(nullptr);
    e["margins"] = marginsJson(i < r.margins.size() ? r.margins[i] : std::nullopt);
    roots.push_back(e);
  }
  json j = {{"time_s", step.time_s},
            {"status", pogo::toString(r.status)},
            {"message", r.message},
            {"warnings", r.warnings},
            {"stable", r.stable},
            {"band_stable", r.band_stable},
            {"fit_iterations", step.fit_iterations},
            {"continued", r.fast && r.fast->continued},
            {"seconds", step.seconds},
            {"roots", roots}};
  if (r.exact) {
    const pogo::Completeness& c = r.exact->completeness;
    j["completeness"] = {{"status", pogo::toString(c.status)},
                         {"count", c.count},
                         {"found", c.found},
                         {"winding", c.winding},
                         {"poles_inside", c.poles_inside}};
  }
  return j;
}

/// The frequency (Hz) and damping ratio of a point's uncoupled root (TrackPoint::uncoupled_s),
/// as Root::frequencyHz and Root::dampingRatio give them for a coupled root.
std::optional<double> uncoupledHz(const pogo::TrackPoint& p) {
  if (!p.uncoupled_s) return std::nullopt;
  return std::abs(p.uncoupled_s->imag()) / (2.0 * std::numbers::pi);
}
std::optional<double> uncoupledDampingRatio(const pogo::TrackPoint& p) {
  if (!p.uncoupled_s || !(std::abs(*p.uncoupled_s) > 0.0)) return std::nullopt;
  return -p.uncoupled_s->real() / std::abs(*p.uncoupled_s);
}

nlohmann::json modeJson(const pogo::TrackedMode& m) {
  json time = json::array(), freq = json::array(), damping = json::array(), gain = json::array();
  json uncoupled_freq = json::array(), uncoupled_damping = json::array();
  for (const pogo::TrackPoint& p : m.points) {
    time.push_back(p.time_s);
    freq.push_back(p.root.frequencyHz());
    damping.push_back(p.root.dampingRatio());
    gain.push_back(p.margins && p.margins->gain.found ? json(p.margins->gain.value)
                                                      : json(nullptr));
    uncoupled_freq.push_back(optionalNumber(uncoupledHz(p)));
    uncoupled_damping.push_back(optionalNumber(uncoupledDampingRatio(p)));
  }
  return {{"id", m.id},
          {"name", m.name},
          {"origin_kind", m.named() ? (m.feed_origin ? "feed" : "structure") : ""},
          {"time_s", time},
          {"frequency_hz", freq},
          {"damping_ratio", damping},
          {"uncoupled_frequency_hz", uncoupled_freq},
          {"uncoupled_damping_ratio", uncoupled_damping},
          {"gain_margin", gain},
          {"min_damping_ratio", m.min_damping_ratio},
          {"min_damping_time_s", m.min_damping_time_s},
          {"first_growth_time_s", optionalNumber(m.first_growth_time_s)},
          {"min_mac", m.min_mac}};
}

/// The margin `which` of a root (phase in degrees), or its neutral frequency; nullopt when
/// there is none.
std::optional<double> marginValue(const std::optional<pogo::RootMargins>& m,
                                  pogo::MarginParameter which, bool frequency) {
  if (!m) return std::nullopt;
  const pogo::Margin& x = which == pogo::MarginParameter::kGain    ? m->gain
                          : which == pogo::MarginParameter::kPhase ? m->phase
                                                                   : m->damping;
  if (!x.found) return std::nullopt;
  if (frequency) return x.neutral_frequency_hz;
  return which == pogo::MarginParameter::kPhase ? x.value * 180.0 / std::numbers::pi : x.value;
}

}  // namespace

nlohmann::json sweepJson(const pogo::SweepResult& sweep) {
  json times = json::array(), steps = json::array(), modes = json::array(), events = json::array();
  for (const pogo::SweepStep& step : sweep.steps) {
    times.push_back(step.time_s);
    steps.push_back(sweepStepJson(step));
  }
  for (const pogo::TrackedMode& m : sweep.modes) modes.push_back(modeJson(m));
  for (const pogo::Coalescence& c : sweep.coalescences) {
    events.push_back({{"feed_mode", c.feed_mode},
                      {"structure_mode", c.structure_mode},
                      {"start_time_s", c.start_time_s},
                      {"end_time_s", c.end_time_s},
                      {"closest_time_s", c.closest_time_s},
                      {"closest_share", c.closest_share},
                      {"frequency_hz", c.frequency_hz},
                      {"coupled_share", c.coupled_share}});
  }
  return {{"times_s", times},
          {"status", pogo::toString(sweep.status)},
          {"status_time_s", optionalNumber(sweep.status_time_s)},
          {"first_growth_time_s", optionalNumber(sweep.first_growth_time_s)},
          {"mean_fit_iterations", sweep.meanFitIterations()},
          {"continued_steps", sweep.continued_steps},
          {"continuation_fallbacks", sweep.continuation_fallbacks},
          {"seconds", sweep.seconds},
          {"steps", steps},
          {"modes", modes},
          {"coalescences", events}};
}

std::string sweepCsv(const pogo::SweepResult& sweep) {
  io::CsvWriter csv({{"time", "s"},
                     {"mode", "1"},
                     {"name", ""},
                     {"kind", ""},
                     {"frequency", "Hz"},
                     {"damping_ratio", "1"},
                     {"real", "rad/s"},
                     {"imag", "rad/s"},
                     {"growing", "1"},
                     {"gain_margin", "1"},
                     {"gain_margin_frequency", "Hz"},
                     {"phase_margin", "deg"},
                     {"damping_margin", "1"},
                     {"mac_with_previous", "1"},
                     {"uncoupled_frequency", "Hz"},
                     {"uncoupled_damping_ratio", "1"}});
  for (const pogo::SweepStep& step : sweep.steps) {
    for (const pogo::TrackedMode& m : sweep.modes) {
      for (const pogo::TrackPoint& p : m.points) {
        if (p.time_s != step.time_s) continue;
        csv.number(p.time_s)
            .integer(m.id)
            .text(m.name)
            .text(pogo::toString(p.root.kind))
            .number(p.root.frequencyHz())
            .number(p.root.dampingRatio())
            .number(p.root.s.real())
            .number(p.root.s.imag())
            .integer(p.root.growing() ? 1 : 0)
            .number(marginValue(p.margins, pogo::MarginParameter::kGain, false))
            .number(marginValue(p.margins, pogo::MarginParameter::kGain, true))
            .number(marginValue(p.margins, pogo::MarginParameter::kPhase, false))
            .number(marginValue(p.margins, pogo::MarginParameter::kDamping, false))
            .number(p.mac_with_previous)
            .number(uncoupledHz(p))
            .number(uncoupledDampingRatio(p))
            .endRow();
      }
    }
  }
  return csv.str();
}

}  // namespace lvstab::report
