// lvstab propulsion — internal: the compliance (ComplianceElement), one unit of change
// (element_kind_internal.h): p_out = p_in, q_out = q_in - sC p_in.
#pragma once

#include <optional>
#include <string>

#include "element_kind_internal.h"

namespace lvstab::propulsion::detail {

template <>
struct ElementKind<ComplianceElement> : KindDefaults {
  static constexpr std::string_view kName = "compliance";
  static constexpr std::string_view kKeys = "propulsion.compliance";

  /// c = {C}.
  static Coefficients prepare(ComplianceElement& element, const PrepareContext& context,
                              const std::string& w);

  static Complex admittance(const SweepElement& e, Complex s) { return s * e.c[0]; }
  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e, Complex s) {
    backwardShunt(w, admittance(e, s));
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex s) {
    forwardShunt(w, admittance(e, s));
  }
  static Matrix2cd transfer(const SweepElement& e, Complex s) {
    const Complex zero(0.0, 0.0);
    const Complex one(1.0, 0.0);
    return makeMatrix(one, zero, -s * e.c[0], one);
  }

  static void leadingOrder(LeadingOrderBuilder& b, const ComplianceElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const ComplianceElement& element,
                         const DuctMotion& motion, const std::string& tag);

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<ComplianceElement> read(const io::NodeView& e, const ReadContext& context);
};

}  // namespace lvstab::propulsion::detail
