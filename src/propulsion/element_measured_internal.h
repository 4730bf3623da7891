// lvstab propulsion — internal: the measured element (MeasuredElement), one unit of change
// (element_kind_internal.h): T(j omega) tabulated, interpolated linearly in frequency; known
// only on the imaginary axis and inside its band (MeasuredElementError elsewhere).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "element_kind_internal.h"

namespace lvstab::propulsion::detail {

template <>
struct ElementKind<MeasuredElement> : KindDefaults {
  static constexpr std::string_view kName = "measured";
  static constexpr std::string_view kKeys = "propulsion.measured";
  static constexpr bool kTabulated = true;

  /// Checks the table (no coefficients: the sweeps read the interpolated T).
  static Coefficients prepare(MeasuredElement& element, const PrepareContext& context,
                              const std::string& w);
  /// T(j omega), interpolated (MeasuredElementError off the axis or outside the band, naming
  /// the element "<prefix>[<index>]").
  static Matrix2cd tabulatedTransfer(const MeasuredElement& element, Complex s,
                                     std::string_view prefix, std::size_t index);

  // A general two-port T: p_out = T11 p_in + T12 q_in, q_out = T21 p_in + T22 q_in.
  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e,
                       Complex /*s*/) {
    const Matrix2cd& t = e.measured;
    const Complex d = t(0, 0) - w.z * t(1, 0);
    w.z = (w.z * t(1, 1) - t(0, 1)) / d;
    w.g.divide(d);
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex /*s*/) {
    const Matrix2cd& t = e.measured;
    const Complex det = t(0, 0) * t(1, 1) - t(0, 1) * t(1, 0);
    const Complex d = t(1, 1) - w.zu * t(1, 0);
    w.zu = (w.zu * t(0, 0) - t(0, 1)) / d;
    w.h.multiply(det / d);
  }
  static Matrix2cd transfer(const SweepElement& e, Complex /*s*/) { return e.measured; }

  static void leadingOrder(LeadingOrderBuilder& b, const MeasuredElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const MeasuredElement& element, const DuctMotion& motion,
                         const std::string& tag);
  static std::string tableSource(const MeasuredElement& element) { return element.source; }

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<MeasuredElement> read(const io::NodeView& e, const ReadContext& context);
};

}  // namespace lvstab::propulsion::detail
