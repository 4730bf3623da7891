// lvstab propulsion — internal: the lumped line (LineElement), one unit of change
// (element_kind_internal.h). Z = R + sL, Y = sC per segment; `segments` equal segments in
// series (docs/propulsion.md, "Feed elements").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "element_kind_internal.h"

namespace lvstab::propulsion::detail {

template <>
struct ElementKind<LineElement> : KindDefaults {
  static constexpr std::string_view kName = "line";
  static constexpr std::string_view kKeys = "propulsion.line";

  /// c = {R, L, C} per segment, count = segments. `segments: auto` (0) is resolved in `line`
  /// (lumping.h, at context.auto_fmax_hz).
  static Coefficients prepare(LineElement& line, const PrepareContext& context,
                              const std::string& w);
  static void timeScales(const LineElement& line, const std::string& w,
                         std::vector<TimeScale>& out);
  static double inletArea(const LineElement& line) { return line.area; }
  static double inertialMass(const LineElement& line, double rho) {
    return rho * line.length / line.segments;
  }

  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e, Complex s) {
    const Complex one(1.0, 0.0);
    const Complex zs = e.c[0] + s * e.c[1];
    const Complex y = s * e.c[2];
    const Complex source = s * e.motion.inertial_mass;
    for (int i = 0; i < e.count; ++i) {
      const Complex d = one + y * w.z;  // shunt at the segment outlet, then the series Z
      w.z = w.z / d + zs;
      w.g.divide(d);
      w.g.add(e.motion.column, -source);
    }
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex s) {
    const Complex one(1.0, 0.0);
    const Complex zs = e.c[0] + s * e.c[1];
    const Complex y = s * e.c[2];
    const Complex source = s * e.motion.inertial_mass;
    for (int i = 0; i < e.count; ++i) {
      w.h.add(e.motion.column, source);
      w.zu += zs;
      const Complex d = one + w.zu * y;
      w.zu /= d;
      w.h.divide(d);
    }
  }
  /// One segment T = [[1, -Z], [-Y, 1 + YZ]], to the power `segments`.
  static Matrix2cd transfer(const SweepElement& e, Complex s);

  static void leadingOrder(LeadingOrderBuilder& b, const LineElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const LineElement& element, const DuctMotion& motion,
                         const std::string& tag);
  static Eigen::Index leadingOrderUnknowns(const LineElement& line) { return line.segments; }
  static Eigen::Index stateVariables(const LineElement& line) {
    return kStateVariablesPerSegment * static_cast<Eigen::Index>(line.segments);
  }
  static constexpr Eigen::Index kStateVariablesPerSegment = 2;

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<LineElement> read(const io::NodeView& e, const ReadContext& context);
};

}  // namespace lvstab::propulsion::detail
