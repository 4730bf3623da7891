// lvstab propulsion — internal: the pump (PumpElement), one unit of change
// (element_kind_internal.h). Z_p = R_p + s L_p; T = [[1 + m + sC_b Z_p, -Z_p], [-sC_b, 1]];
// it moves with its own node, and under the seed's joints its motion injects A_p xdot_pump at
// its outlet (seed T^S). Its F3 force row is the generic code's (FeedSystem, Network).
#pragma once

#include <optional>
#include <string>

#include "element_kind_internal.h"

namespace lvstab::propulsion::detail {

template <>
struct ElementKind<PumpElement> : KindDefaults {
  static constexpr std::string_view kName = "pump";
  static constexpr std::string_view kKeys = "propulsion.pump";
  static constexpr bool kIsPump = true;

  /// c = {R_p, L_p, C_b, 1 + m, A_p}.
  static Coefficients prepare(PumpElement& pump, const PrepareContext& context,
                              const std::string& w);
  static double inletArea(const PumpElement& pump) { return pump.inlet_area; }
  static const std::string* ownNode(const PumpElement& pump) { return &pump.node; }

  /// at_pin: the downstream equivalent at the pump inlet (pump side).
  static void backward(Downstream& w, Downstream& at_pin, const SweepElement& e, Complex s) {
    const Complex zz = w.z + e.c[0] + s * e.c[1];  // Z + Z_p
    const Complex d = e.c[3] + s * e.c[2] * zz;    // (1 + m) + s C_b (Z + Z_p)
    w.g.add(e.pump_column, zz * e.pump_injection);
    w.g.divide(d);
    w.z = zz / d;
    at_pin = w;
  }
  /// at_pin: the upstream equivalent at the pump inlet (pump side).
  static void forward(Upstream& w, Upstream& at_pin, const SweepElement& e, Complex s) {
    const Complex one(1.0, 0.0);
    at_pin = w;
    const Complex d = one + s * e.c[2] * w.zu;  // 1 + s C_b Zu
    w.h.add(e.pump_column, w.zu * e.pump_injection);
    w.h.multiply(e.c[3] / d);
    w.zu = e.c[3] * w.zu / d + e.c[0] + s * e.c[1];
  }
  static Matrix2cd transfer(const SweepElement& e, Complex s) {
    const Complex one(1.0, 0.0);
    const Complex zp = e.c[0] + s * e.c[1];
    const Complex scb = s * e.c[2];
    return makeMatrix(e.c[3] + scb * zp, -zp, -scb, one);
  }

  static void leadingOrder(LeadingOrderBuilder& b, const PumpElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const PumpElement& element, const DuctMotion& motion,
                         const std::string& tag);

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<PumpElement> read(const io::NodeView& e, const ReadContext& context);

  // ---- the pump's force F3 on its node (seed eq. 6), N_p = `pumps` parallel pumps, from the
  // pressure p_pin and flow q_pin entering one of them; `velocity_term` 1 for the seed's
  // rho Q_s xdot_pump, 0 under the relative kinematics (2 rho Q_s q_rel / A_p only).

  /// F3 = N_p (-A_p p_pin - rho Q_s (2 q_pin / A_p + velocity_term xdot_pump)).
  static Complex force(double pumps, double inlet_area, double rho, double steady_flow,
                       double velocity_term, Complex p_pin, Complex q_pin, double xdot_pump) {
    return pumps * (-inlet_area * p_pin -
                    rho * steady_flow * (2.0 * q_pin / inlet_area + velocity_term * xdot_pump));
  }
  /// F3 / s as s -> +inf: -N_p A_p P_pin (the flow terms are O(1)).
  static double leadingOrderForce(double pumps, double inlet_area, double p_pin_lead) {
    return -pumps * inlet_area * p_pin_lead;
  }
  /// F3 into the state space's output row `row` (seed momentum term at the pump's `column`).
  static void stateSpaceForce(Outputs& o, Eigen::Index row, double pumps, const PumpElement& pump,
                              double rho, const Expr& p_pin, const Expr& q_pin, bool seed_momentum,
                              Eigen::Index column) {
    o.add(row, -pumps * pump.inlet_area, p_pin);
    o.add(row, -pumps * rho * pump.steady_flow * 2.0 / pump.inlet_area, q_pin);
    if (seed_momentum) o.du(row, column) += -pumps * rho * pump.steady_flow;
  }
};

}  // namespace lvstab::propulsion::detail
