// lvstab pogo — internal: the check of the state-space form of R (state_space_fit.h) (not
// installed; src/pogo and the tests only).
#pragma once

#include <chrono>
#include <string>

#include "lvstab/pogo/state_space_fit.h"

namespace lvstab::pogo::detail {

/// `fit` (the form of a state space of `states` states) compared with the network's own R(s)
/// at the check points of stateSpaceFit: kept when they agree within kStateSpaceFitAgreement,
/// else none and the message gives the difference (`why`: what the caller knows of the cause).
/// StateSpaceFit::seconds counts from `started`.
StateSpaceFitResult checkedStateSpaceFit(
    const propulsion::Network& network, const Band& band, ImpedanceFit fit, Eigen::Index states,
    const std::string& why = {},
    std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now());

}  // namespace lvstab::pogo::detail
