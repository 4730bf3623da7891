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

// The cavitation compliance grounds the inlet's order-s pressure; the gain multiplies it; the
// pump's inertance carries it.
void ElementKind<PumpElement>::leadingOrder(LeadingOrderBuilder& b, const PumpElement& pump,
                                            const DuctMotion& /*motion*/) {
  b.pumpInlet();
  if (pump.cavitation_compliance > 0.0) b.ground();
  b.pressureGain(1.0 + pump.gain);
  b.pumpMotion(pump.inlet_area);
  b.seriesInertance(pump.inertance);
}

void ElementKind<PumpElement>::stateSpace(StateStation& st, const PumpElement& pump,
                                          const DuctMotion& /*motion*/, const std::string& tag) {
  Expr p_pin = st.p;
  const Expr q_pin = st.q;
  if (pump.cavitation_compliance > 0.0) {
    st.shuntC(pump.cavitation_compliance, "at the pump inlet " + tag);
    p_pin = st.p;  // the same pressure, now a state
  }
  const int column = st.pumpInlet(p_pin, q_pin);
  st.p *= 1.0 + pump.gain;
  if (!st.terms.node_joints) st.q.u(column) += pump.inlet_area;  // seed T^S (relative: joint)
  st.series(pump.resistance, pump.inertance, "the pump " + tag);
}

}  // namespace lvstab::propulsion::detail
