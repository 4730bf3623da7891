// lvstab — the CSV files of a flight loop analysis (lvstab/report/flight_csv.h).
#include "lvstab/report/flight_csv.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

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

}  // namespace lvstab::report
