// The flight-control figures of a report: Bode and Nichols of the loop broken at the
// actuator with every margin marked, the Nyquist plot near -1, the open- and closed-loop
// poles, the attitude-step, gust and shear responses; for a sweep, margins and closed-loop
// poles against flight time.
#pragma once

#include <vector>

#include "lvstab/flight/loop_analysis.h"
#include "lvstab/flight/time_response.h"
#include "lvstab/view/report.h"

namespace lvstab::view {

/// Longest time response drawn (points per trace); longer responses are decimated evenly.
inline constexpr int kMaxResponsePoints = 2000;

std::vector<Figure> flightFigures(const flight::LoopAnalysis& analysis,
                                  const std::vector<flight::TimeResponse>& responses);

std::vector<Figure> flightSweepFigures(const std::vector<flight::LoopAnalysis>& sweep);

}  // namespace lvstab::view
