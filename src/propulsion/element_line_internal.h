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

  /// c = {R, L, C, pi-section ? 1 : 0} per segment, count = segments. `segments: auto` (0) is
  /// resolved in `line` (lumping.h, at context.auto_fmax_hz).
  static Coefficients prepare(LineElement& line, const PrepareContext& context,
                              const std::string& w);
  static void timeScales(const LineElement& line, const std::string& w,
                         std::vector<TimeScale>& out);
  static double inletArea(const LineElement& line) { return line.area; }
  static double inertialMass(const LineElement& line, double rho) {
    return rho * line.length / line.segments;
  }

  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e, Complex s) {
    const Complex zs = e.c[0] + s * e.c[1];
    const Complex y = s * e.c[2];
    const Complex source = s * e.motion.inertial_mass;
    const bool pi = isPiSection(e);
    if (pi) shunt(w, 0.5 * y);  // the outlet half of the last segment's compliance
    for (int i = 0; i < e.count; ++i) {
      // shunt at the segment outlet (pi: the inlet half of the next one, merged), then Z
      if (!pi) shunt(w, y);
      w.z += zs;
      w.g.add(e.motion.column, -source);
      if (pi) shunt(w, i + 1 == e.count ? 0.5 * y : y);
    }
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex s) {
    const Complex zs = e.c[0] + s * e.c[1];
    const Complex y = s * e.c[2];
    const Complex source = s * e.motion.inertial_mass;
    const bool pi = isPiSection(e);
    if (pi) shunt(w, 0.5 * y);  // the inlet half of the first segment's compliance
    for (int i = 0; i < e.count; ++i) {
      w.h.add(e.motion.column, source);
      w.zu += zs;
      shunt(w, pi && i + 1 == e.count ? 0.5 * y : y);
    }
  }
  /// c[3] = 1: pi-sections (LineSection::kPi), else L-sections.
  static bool isPiSection(const SweepElement& e) { return e.c[3] != 0.0; }
  static void shunt(Downstream& w, Complex y) {
    const Complex d = Complex(1.0, 0.0) + y * w.z;
    w.z /= d;
    w.g.divide(d);
  }
  static void shunt(Upstream& w, Complex y) {
    const Complex d = Complex(1.0, 0.0) + w.zu * y;
    w.zu /= d;
    w.h.divide(d);
  }
  /// One segment to the power `segments`: L-section [[1, -Z], [-Y, 1 + YZ]], pi-section
  /// [[1 + YZ/2, -Z], [-Y (1 + YZ/4), 1 + YZ/2]].
  static Matrix2cd transfer(const SweepElement& e, Complex s);

  static void leadingOrder(LeadingOrderBuilder& b, const LineElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const LineElement& element, const DuctMotion& motion,
                         const std::string& tag);
  static Eigen::Index leadingOrderUnknowns(const LineElement& line) {
    return line.segments + (line.section == LineSection::kPi ? 1 : 0);
  }
  static Eigen::Index stateVariables(const LineElement& line) {
    const Eigen::Index extra_half = line.section == LineSection::kPi ? 1 : 0;
    return kStateVariablesPerSegment * static_cast<Eigen::Index>(line.segments) + extra_half;
  }
  static constexpr Eigen::Index kStateVariablesPerSegment = 2;

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<LineElement> read(const io::NodeView& e, const ReadContext& context);
};

}  // namespace lvstab::propulsion::detail
