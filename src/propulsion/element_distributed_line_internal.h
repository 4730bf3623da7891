// lvstab propulsion — internal: the distributed (transmission) line (DistributedLineElement),
// one unit of change (element_kind_internal.h). Transcendental in s: w = sqrt((R + sL) sC),
// T = [[cosh w, -(R + sL) sinh(w)/w], [-sC sinh(w)/w, cosh w]].
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "element_kind_internal.h"

namespace lvstab::propulsion::detail {

template <>
struct ElementKind<DistributedLineElement> : KindDefaults {
  static constexpr std::string_view kName = "distributed_line";
  static constexpr std::string_view kKeys = "propulsion.distributed_line";
  static constexpr bool kTranscendental = true;

  /// c = {R, L, C, A} of the whole line.
  static Coefficients prepare(DistributedLineElement& line, const PrepareContext& context,
                              const std::string& w);
  static void timeScales(const DistributedLineElement& line, const std::string& w,
                         std::vector<TimeScale>& out);
  static double inletArea(const DistributedLineElement& line) { return line.area; }
  static double inertialMass(const DistributedLineElement& line, double rho) {
    return rho * line.length;
  }

  static void backward(Downstream& w, Downstream& /*at_pin*/, const SweepElement& e, Complex s) {
    const Complex one(1.0, 0.0);
    const Complex series = e.c[0] + s * e.c[1];
    const Complex shunt = s * e.c[2];
    const LineFunctions f = lineFunctions(series, shunt);
    // Uniform inertial pressure: the particular solution q = k xdot, p = 0.
    const Complex k_part = particularFlow(e.motion.inertial_mass, e.c[3], series, s);
    w.g.add(e.motion.column, w.z * k_part);
    const Complex d = one + w.z * shunt * f.tanhc;
    w.z = (w.z + series * f.tanhc) / d;
    w.g.multiply(f.sech / d);
    w.g.add(e.motion.column, -w.z * k_part);
  }
  static void forward(Upstream& w, Upstream& /*at_pin*/, const SweepElement& e, Complex s) {
    const Complex one(1.0, 0.0);
    const Complex series = e.c[0] + s * e.c[1];
    const Complex shunt = s * e.c[2];
    const LineFunctions f = lineFunctions(series, shunt);
    const Complex k_part = particularFlow(e.motion.inertial_mass, e.c[3], series, s);
    w.h.add(e.motion.column, -w.zu * k_part);
    const Complex d = one + w.zu * shunt * f.tanhc;
    w.zu = (w.zu + series * f.tanhc) / d;
    w.h.multiply(f.sech / d);
    w.h.add(e.motion.column, w.zu * k_part);
  }
  static Matrix2cd transfer(const SweepElement& e, Complex s);

  static void leadingOrder(LeadingOrderBuilder& b, const DistributedLineElement& element,
                           const DuctMotion& motion);
  static void stateSpace(StateStation& st, const DistributedLineElement& element,
                         const DuctMotion& motion, const std::string& tag);

  /// Reads the element's fields from its map (its keys already checked against kKeys);
  /// problems are recorded at their field paths (nullopt: nothing usable).
  static std::optional<DistributedLineElement> read(const io::NodeView& e,
                                                    const ReadContext& context);
};

}  // namespace lvstab::propulsion::detail
