// lvstab — the CSV files of a flight loop analysis (lvstab/report/flight_csv.h).
#include "lvstab/report/flight_csv.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <fmt/format.h>

#include "lvstab/io/csv.h"

namespace lvstab::report {

namespace {

std::vector<io::CsvColumn> frequencyColumns() {
  return {{"omega", "rad/s"}, {"L_re", "1"}, {"L_im", "1"}, {"gain", "dB"}, {"phase", "deg"}};
}

void addPoint(io::CsvWriter& csv, const flight::FrequencyPoint& p) {
  csv.number(p.omega_rad_s)
      .number(p.L.real())
      .number(p.L.imag())
      .number(20.0 * std::log10(std::abs(p.L)))
      .number(std::arg(p.L) * 180.0 / std::numbers::pi)
      .endRow();
}

}  // namespace

std::string frequencyResponseCsv(const flight::LoopAnalysis& result) {
  io::CsvWriter csv(frequencyColumns());
  for (const flight::FrequencyPoint& p : result.frequency_response) addPoint(csv, p);
  return csv.str();
}

std::string coupledFrequencyCsv(const flight::CoupledAnalysis& result) {
  io::CsvWriter csv({{"loop", ""},
                     {"omega", "rad/s"},
                     {"L_re", "1"},
                     {"L_im", "1"},
                     {"gain", "dB"},
                     {"phase", "deg"}});
  for (const flight::CoupledLoop& l : result.loops) {
    for (const flight::FrequencyPoint& p : l.analysis.frequency_response) {
      csv.text(flight::channelName(l.channel));
      addPoint(csv, p);
    }
  }
  return csv.str();
}

std::vector<const flight::FlexibleModeSummary*> bendingModes(const flight::LoopAnalysis& r) {
  std::vector<const flight::FlexibleModeSummary*> bending;
  for (const flight::FlexibleModeSummary& m : r.flexible_modes) {
    if (!m.slosh) bending.push_back(&m);
  }
  return bending;
}

std::size_t maxBendingModes(const std::vector<flight::LoopAnalysis>& results) {
  std::size_t most = 0;
  for (const flight::LoopAnalysis& r : results) most = std::max(most, bendingModes(r).size());
  return most;
}

bool anySampled(const std::vector<flight::LoopAnalysis>& results) {
  return std::any_of(results.begin(), results.end(),
                     [](const flight::LoopAnalysis& r) { return r.sample_time_s > 0.0; });
}

std::string flightSweepCsv(const std::vector<flight::LoopAnalysis>& results,
                           const std::vector<std::string>& loops) {
  const std::size_t bending = maxBendingModes(results);
  std::vector<io::CsvColumn> columns = {{"time", "s"},
                                        {"open_loop_unstable_poles", "1"},
                                        {"closed_loop_unstable_eigenvalues", "1"},
                                        {"nyquist_closed_loop_unstable", "1"},
                                        {"closed_loop_stable", "1"},
                                        {"status", ""},
                                        {"rigid_gain_margin", "dB"},
                                        {"rigid_lower_gain_margin", "dB"},
                                        {"rigid_upper_gain_margin", "dB"},
                                        {"rigid_phase_margin", "deg"},
                                        {"aero_gain_margin", "dB"},
                                        {"delay_margin", "s"},
                                        {"nyquist_distance", "1"},
                                        {"disk_margin_alpha", "1"}};
  const bool sampled = anySampled(results);
  if (sampled) {
    columns.push_back({"sample_time", "s"});
    columns.push_back({"closed_loop_spectral_radius", "1"});
  }
  for (std::size_t k = 0; k < bending; ++k) {
    columns.push_back({fmt::format("bending_{}_peak_gain", k + 1), "dB"});
    columns.push_back({fmt::format("bending_{}_peak_frequency", k + 1), "rad/s"});
  }
  if (!loops.empty()) columns.insert(columns.begin() + 1, {"loop", ""});
  io::CsvWriter csv(std::move(columns));
  for (std::size_t i = 0; i < results.size(); ++i) {
    const flight::LoopAnalysis& r = results[i];
    csv.number(r.time_s);
    if (!loops.empty()) csv.text(loops[i]);
    csv.integer(r.open_loop_unstable)
        .integer(r.closed_loop_unstable_eigen)
        .integer(r.nyquist_unstable)
        .integer(r.closed_loop_stable ? 1 : 0)
        .text(flight::analysisStatusName(r.status))
        .number(r.rigid_gain_margin_db)
        .number(r.rigid_lower_gain_margin_db)
        .number(r.rigid_upper_gain_margin_db)
        .number(r.rigid_phase_margin_deg)
        .number(r.aero_gain_margin_db)
        .number(r.delay_margin_s)
        .number(r.nyquist_distance)
        .number(r.disk_margin);
    if (sampled) csv.number(r.sample_time_s).number(r.closed_loop_spectral_radius);
    const std::vector<const flight::FlexibleModeSummary*> modes = bendingModes(r);
    for (std::size_t k = 0; k < bending; ++k) {
      if (k < modes.size()) {
        csv.number(modes[k]->peak_gain_db).number(modes[k]->peak_omega_rad_s);
      } else {
        csv.empty().empty();
      }
    }
    csv.endRow();
  }
  return csv.str();
}

}  // namespace lvstab::report
