// lvstab — the CSV files of a flight loop analysis, shared by `lvstab flight --frequency-csv`
// and the bindings.
#pragma once

#include <string>

#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/loop_analysis.h"

namespace lvstab::report {

/// The open-loop frequency response L(j omega) of a loop: columns omega [rad/s], L_re [1],
/// L_im [1], gain [dB] (20 log10 |L|), phase [deg] (arg L); one row per frequency point.
std::string frequencyResponseCsv(const flight::LoopAnalysis& result);

/// The coupled form's: a first column `loop` (pitch, yaw, roll; each loop broken with the
/// others closed), then the columns of frequencyResponseCsv.
std::string coupledFrequencyCsv(const flight::CoupledAnalysis& result);

}  // namespace lvstab::report
