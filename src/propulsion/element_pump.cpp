// lvstab — the pump (element_pump_internal.h).
#include <cmath>

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "element_pump_internal.h"
#include "lvstab/io/document.h"
#include "lvstab/io/model_keys.h"
#include "lvstab/io/schedule.h"
#include "lvstab/propulsion/inlet_pressure.h"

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

namespace {

using io::Check;
using io::NodeView;

/// C_b and m from the pump's `inlet_pressure:` tables (lvstab/propulsion/inlet_pressure.h).
struct InletValues {
  std::optional<double> cavitation_compliance;
  std::optional<double> gain;
};

/// The abscissa of the tables: `pressure` (Pa) or `npsh` (m), strictly increasing.
std::vector<double> inletAbscissa(const NodeView& inlet, bool npsh) {
  const char* key = npsh ? "npsh" : "pressure";
  std::vector<double> x = inlet.requiredNumberList(key, npsh ? Check::kAny : Check::kPositive);
  if (inlet.has(key) && x.size() < 2) {
    inlet.problemAt(key, fmt::format("expected at least 2 points, found {}", x.size()));
    return {};
  }
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) {
      inlet.problemAt(key, fmt::format("expected strictly increasing values: {}[{}] = {} after "
                                       "{}[{}] = {}",
                                       key, i, x[i], key, i - 1, x[i - 1]));
      return {};
    }
  }
  return x;
}

/// The value of the table `key` (listed against `x`) at `at`, or nullopt when absent.
std::optional<double> inletTableValue(const NodeView& inlet, const char* key,
                                      const std::vector<double>& x, double at, Check check) {
  if (!inlet.has(key)) return std::nullopt;
  const std::vector<double> y = inlet.requiredNumberList(key, check);
  if (x.empty() || !std::isfinite(at)) return std::nullopt;
  if (y.size() != x.size()) {
    inlet.problemAt(key, fmt::format("expected {} values (one per point of the pressure or npsh "
                                     "list), found {}",
                                     x.size(), y.size()));
    return std::nullopt;
  }
  if (!std::all_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); })) {
    return std::nullopt;
  }
  return io::Scheduled::table(x, y, inlet.path() + "." + key).at(at);
}

InletValues readInletPressure(const NodeView& inlet, const Suction& suction) {
  inlet.allowOnlyKeys(io::modelKeys("propulsion.inlet_pressure"));
  const bool npsh = inlet.has("npsh");
  if (npsh == inlet.has("pressure")) {
    inlet.problem(
        "expected exactly one of `pressure` (Pa) or `npsh` (m): the points of the "
        "cavitation_compliance and gain tables");
  }
  if (!suction.ullage_pressure_pa || !suction.axial_acceleration_m_s2) {
    inlet.problem(
        fmt::format("the inlet pressure p_u + rho a_x (h_T + dz) - dp_loss needs "
                    "{}.ullage_pressure (p_u, Pa) and propulsion.axial_acceleration (a_x, m/s^2)",
                    suction.tank_path));
  }
  InletPressureInputs in;
  in.outlet_to_pump_height_m = inlet.numberOr("line_height", 0.0);
  in.line_loss_pa = inlet.numberOr("line_loss", 0.0, Check::kNonNegative);
  const double vapor_pa = npsh ? inlet.requiredNumber("vapor_pressure", Check::kNonNegative) : 0.0;
  if (!npsh && inlet.has("vapor_pressure")) {
    inlet.problemAt("vapor_pressure", "is used only with `npsh` tables");
  }
  const std::vector<double> x = inletAbscissa(inlet, npsh);
  double at = std::numeric_limits<double>::quiet_NaN();
  if (suction.ullage_pressure_pa && suction.axial_acceleration_m_s2) {
    in.ullage_pressure_pa = *suction.ullage_pressure_pa;
    in.density_kg_m3 = suction.density_kg_m3;
    in.axial_acceleration_m_s2 = *suction.axial_acceleration_m_s2;
    in.liquid_height_m = suction.liquid_height_m;
    const double p_in = pumpInletPressure(in);
    at = npsh ? netPositiveSuctionHead(p_in, vapor_pa, in.density_kg_m3) : p_in;
    if (!x.empty() && std::isfinite(at) && (at < x.front() || at > x.back())) {
      if (suction.collecting) {
        at = std::clamp(at, x.front(), x.back());  // checked at every knot time afterwards
      } else {
        inlet.problem(fmt::format(
            "the inlet {} {:.6g} {} is outside the table [{:g}, {:g}] {}: p_in = p_u + rho a_x "
            "(h_T + dz) - dp_loss = {:g} + {:g} x {:g} x ({:g} + {:g}) - {:g} = {:.6g} Pa",
            npsh ? "NPSH" : "pressure", at, npsh ? "m" : "Pa", x.front(), x.back(),
            npsh ? "m" : "Pa", in.ullage_pressure_pa, in.density_kg_m3, in.axial_acceleration_m_s2,
            in.liquid_height_m, in.outlet_to_pump_height_m, in.line_loss_pa, p_in));
        at = std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  InletValues out;
  out.cavitation_compliance =
      inletTableValue(inlet, "cavitation_compliance", x, at, Check::kNonNegative);
  out.gain = inletTableValue(inlet, "gain", x, at, Check::kAny);
  if (!inlet.has("cavitation_compliance") && !inlet.has("gain")) {
    inlet.problem("expected a `cavitation_compliance` or a `gain` table (or both)");
  }
  return out;
}

/// The pump's `key`: its table of the inlet pressure or the key itself, exactly one.
double pumpValue(const NodeView& e, const char* key, const std::optional<NodeView>& inlet,
                 std::optional<double> from_inlet, Check check) {
  const bool in_table = inlet && inlet->has(key);
  if (in_table && e.has(key)) {
    e.problemAt(key, fmt::format("given twice: as the pump's `{}` and as the table "
                                 "inlet_pressure.{} (keep one)",
                                 key, key));
    return 0.0;
  }
  if (in_table) return from_inlet.value_or(0.0);
  return e.requiredNumber(key, check);
}

}  // namespace

std::optional<PumpElement> ElementKind<PumpElement>::read(const io::NodeView& e,
                                                          const ReadContext& context) {
  if (context.pumps != nullptr && ++*context.pumps > 1) {
    e.problemAt("type",
                "a second pump: the feed line must have exactly one pump element (R(s) has "
                "one pump velocity column)");
  }
  PumpElement p;
  p.node = e.requiredString("node");
  checkNode(e, "node", p.node, context.structure_nodes);
  p.inlet_area = e.requiredNumber("inlet_area", Check::kPositive);
  const std::optional<NodeView> inlet = e.optionalChild("inlet_pressure");
  const InletValues from_inlet = inlet ? readInletPressure(*inlet, context.suction) : InletValues{};
  p.cavitation_compliance = pumpValue(e, "cavitation_compliance", inlet,
                                      from_inlet.cavitation_compliance, Check::kNonNegative);
  p.gain = pumpValue(e, "gain", inlet, from_inlet.gain, Check::kAny);
  if (std::isfinite(p.gain) && p.gain <= -1.0) {
    e.problemAt("gain", fmt::format("expected a number > -1 (1 + m is the pump pressure "
                                    "gain), found {}",
                                    p.gain));
  }
  p.resistance = e.numberOr("resistance", 0.0, Check::kNonNegative);
  p.inertance = e.numberOr("inertance", 0.0, Check::kNonNegative);
  p.steady_flow = e.requiredNumber("steady_flow", Check::kNonNegative);
  return p;
}

}  // namespace lvstab::propulsion::detail
