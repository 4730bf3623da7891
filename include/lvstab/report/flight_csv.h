// lvstab — the CSV files of a flight loop analysis, shared by `lvstab flight --frequency-csv`
// and the bindings.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/loop_analysis.h"

namespace lvstab::report {

/// The open-loop frequency response L(j omega) of a loop: columns omega [rad/s], L_re [1],
/// L_im [1], gain [dB] (20 log10 |L|), phase [deg] (arg L); one row per frequency point.
std::string frequencyResponseCsv(const flight::LoopAnalysis& result);

/// The coupled form's: a first column `loop` (pitch, yaw, roll; each loop broken with the
/// others closed), then the columns of frequencyResponseCsv.
std::string coupledFrequencyCsv(const flight::CoupledAnalysis& result);

/// The bending modes (not slosh) of one analysis, in model order.
std::vector<const flight::FlexibleModeSummary*> bendingModes(const flight::LoopAnalysis& r);

/// The most bending modes at any time of a sweep: the sweep table and CSV have that many
/// peak columns, empty where a time has fewer.
std::size_t maxBendingModes(const std::vector<flight::LoopAnalysis>& results);

/// Whether any time of a sweep has a sampled-data autopilot (then T and max|z| are columns).
bool anySampled(const std::vector<flight::LoopAnalysis>& results);

/// The sweep as CSV (`lvstab flight --sweep --csv`): one row per flight time, one column per
/// value (docs/flight.md). With `loops` (the coupled form), a `loop` column names each row's
/// loop.
std::string flightSweepCsv(const std::vector<flight::LoopAnalysis>& results,
                           const std::vector<std::string>& loops = {});

}  // namespace lvstab::report
