// lvstab flight — the frozen-time analysis of the coupled three-axis form
// (`flight.coupled: true`): the coupled closed-loop poles, and each loop (pitch, yaw, roll)
// broken at its actuator input with the other two closed, analysed as analyze() analyses a
// plane's loop (every margin kind, Nyquist count, flexible modes, requirements).
#pragma once

#include <string>
#include <vector>

#include "lvstab/core/status.h"
#include "lvstab/flight/coupled_equations.h"
#include "lvstab/flight/flight_model.h"
#include "lvstab/flight/loop_analysis.h"

namespace lvstab::flight {

const char* channelName(Channel channel);

/// Everything of the coupled form at one flight time.
struct FrozenCoupled {
  double time_s = 0;
  FrozenPlane pitch, yaw;
  RollChannel roll;
  CouplingTerms couplings;
};

/// Evaluates both planes, the roll channel and the couplings at `time_s`. Throws InputError
/// when the model is not coupled (no `coupled: true`) or a value is out of its table.
FrozenCoupled evaluateCoupled(const FlightModel& model, double time_s);

/// Times covered by every table of the coupled model (both planes, roll, couplings).
std::optional<std::pair<double, double>> coupledTimeRange(const FlightModel& model);

struct CoupledLoop {
  Channel channel = Channel::kPitch;
  /// The loop broken at this channel's actuator input, the others closed. Its
  /// closed_loop_poles are the coupled closed loop's (the same for every loop); the flexible
  /// modes grouped are the broken plane's own (none for roll); tail-wags-dog and trim are the
  /// plane's.
  LoopAnalysis analysis;
};

struct CoupledAnalysis {
  double time_s = 0;
  std::vector<Pole> airframe_poles;     ///< the coupled airframe
  std::vector<Pole> closed_loop_poles;  ///< the coupled closed loop (Pade delays)
  std::vector<std::string> closed_loop_states;
  std::vector<CoupledLoop> loops;  ///< pitch, yaw, roll
  /// Every loop's analysis agrees on a stable closed loop.
  [[nodiscard]] bool closedLoopStable() const;
  /// The worst of the loops' outcomes.
  [[nodiscard]] Status outcome() const;
  [[nodiscard]] std::string briefReport() const;
  [[nodiscard]] std::string fullReport() const;
};

CoupledAnalysis analyzeCoupled(const FrozenCoupled& frozen, const AnalysisOptions& options = {});
/// The same, reusing `workspace` between the frozen times of a sweep.
CoupledAnalysis analyzeCoupled(const FrozenCoupled& frozen, const AnalysisOptions& options,
                               AnalysisWorkspace& workspace);

}  // namespace lvstab::flight
