// lvstab — the text tables of the sensitivities (`lvstab sensitivity`): per band root the
// parameters ranked by their effect on the damping ratio, and the flight loop's margins and
// closed-loop poles per parameter.
#pragma once

#include <cstddef>
#include <string>

#include "lvstab/uncertainty/flight_sensitivity.h"
#include "lvstab/uncertainty/sensitivity.h"

namespace lvstab::report {

/// Ranked rows printed per root by sensitivityText.
inline constexpr std::size_t kSensitivityTableRows = 12;

/// Per band root: "root f Hz, damping ratio ...", then the first `rows` parameters of
/// RootSensitivities::ranking() with value, p dzeta/dp, p df/dp and dzeta/dp (or why a
/// parameter is not differentiable).
std::string sensitivityText(const uncertainty::SensitivityResult& result,
                            std::size_t rows = kSensitivityTableRows);

/// The flight loop at its time: p dM/dp of every margin M, then p dzeta/dp of every
/// closed-loop pole, per parameter.
std::string flightSensitivityText(const uncertainty::FlightSensitivityResult& result);

}  // namespace lvstab::report
