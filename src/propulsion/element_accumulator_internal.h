// lvstab propulsion — internal: the accumulator (AccumulatorElement), one unit of change
// (element_kind_internal.h): a side branch Z_a = R_a + s L_a + 1/(s C_a); p_out = p_in,
// q_out = q_in - p_in / Z_a.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "element_kind_internal.h"

namespace lvstab::propulsion::detail {

template <>
struct ElementKind<AccumulatorElement> : KindDefaults {
  static constexpr std::string_view kName = "accumulator";
  static constexpr std::string_view kKeys = "propulsion.accumulator";

  /// c = {C_a, R_a C_a, L_a C_a}.
  static Coefficients prepare(AccumulatorElement& element, const PrepareContext& context,
                              const std::string& w);
  static void timeScales(const AccumulatorElement& element, const std::string& w,
                         std::vector<TimeScale>& out);

  /// 1/Z_a = s C_a / (1 + s R_a C_a + s^2 L_a C_a).
  static Complex admittance(const SweepElement& e, Complex s) {
    const Complex one(1.0, 0.0);
    return s * e.c[0] / (one + s * e.c[1] + s * s * e.c[2]);
  }
  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e, Complex s) {
    backwardShunt(w, admittance(e, s));
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex s) {
    forwardShunt(w, admittance(e, s));
  }
  static Matrix2cd transfer(const SweepElement& e, Complex s) {
    const Complex zero(0.0, 0.0);
    const Complex one(1.0, 0.0);
    return makeMatrix(one, zero, -admittance(e, s), one);
  }

  static void leadingOrder(LeadingOrderBuilder& b, const AccumulatorElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const AccumulatorElement& element,
                         const DuctMotion& motion, const std::string& tag);

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<AccumulatorElement> read(const io::NodeView& e, const ReadContext& context);
};

}  // namespace lvstab::propulsion::detail
