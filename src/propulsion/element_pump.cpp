// lvstab — the pump (element_pump_internal.h).
#include <cmath>

#include <fmt/format.h>

#include "element_pump_internal.h"

namespace lvstab::propulsion::detail {

Coefficients ElementKind<PumpElement>::prepare(PumpElement& pump, const PrepareContext& /*context*/,
                                               const std::string& w) {
  requirePositive(pump.inlet_area, w + ".inlet_area");
  requireNonNegative(pump.cavitation_compliance, w + ".cavitation_compliance");
  if (!(pump.gain > -1.0) || !std::isfinite(pump.gain)) {
    throw InputError(fmt::format("{}.gain: expected a number > -1, found {}", w, pump.gain));
  }
  requireNonNegative(pump.resistance, w + ".resistance");
  requireNonNegative(pump.inertance, w + ".inertance");
  requireNonNegative(pump.steady_flow, w + ".steady_flow");
  Coefficients k;
  k.c[0] = pump.resistance;
  k.c[1] = pump.inertance;
  k.c[2] = pump.cavitation_compliance;
  k.c[3] = 1.0 + pump.gain;
  k.c[4] = pump.inlet_area;
  return k;
}

}  // namespace lvstab::propulsion::detail
