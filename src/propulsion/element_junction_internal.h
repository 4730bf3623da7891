// lvstab propulsion — internal: the symmetric junction (JunctionElement), one unit of change
// (element_kind_internal.h): `branches` equal parallel branches downstream; p_out = p_in,
// q_out = q_in / N.
#pragma once

#include <optional>
#include <string>

#include "element_kind_internal.h"

namespace lvstab::propulsion::detail {

template <>
struct ElementKind<JunctionElement> : KindDefaults {
  static constexpr std::string_view kName = "junction";
  static constexpr std::string_view kKeys = "propulsion.junction";

  /// count = branches = N, c = {1/N}.
  static Coefficients prepare(JunctionElement& element, const PrepareContext& context,
                              const std::string& w);
  static int branches(const JunctionElement& element) { return element.branches; }

  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e,
                       Complex /*s*/) {
    w.z = w.z * e.c[0];
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex /*s*/) {
    w.zu = w.zu * static_cast<double>(e.count);
  }
  static Matrix2cd transfer(const SweepElement& e, Complex /*s*/) {
    const Complex zero(0.0, 0.0);
    const Complex one(1.0, 0.0);
    return makeMatrix(one, zero, zero, Complex(e.c[0], 0.0));
  }

  static void leadingOrder(LeadingOrderBuilder& b, const JunctionElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const JunctionElement& element, const DuctMotion& motion,
                         const std::string& tag);

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<JunctionElement> read(const io::NodeView& e, const ReadContext& context);
};

}  // namespace lvstab::propulsion::detail
