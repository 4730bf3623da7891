// lvstab — the distributed line (element_distributed_line_internal.h).
#include <cmath>

#include "element_distributed_line_internal.h"
#include "lvstab/io/document.h"

namespace lvstab::propulsion::detail {

namespace {

// sinh(w)/w, accurate near w = 0 (its Taylor series below kLineSeriesBelowAbsW).
Complex sinhc(Complex w) {
  if (std::abs(w) < kLineSeriesBelowAbsW) {
    const Complex w2 = w * w;
    return 1.0 + w2 / 6.0 + w2 * w2 / 120.0;
  }
  return std::sinh(w) / w;
}

}  // namespace

Coefficients ElementKind<DistributedLineElement>::prepare(DistributedLineElement& line,
                                                          const PrepareContext& context,
                                                          const std::string& w) {
  requireLineFields(line, w);
  const double rho = context.density;
  Coefficients k;
  k.c[0] = line.resistance;
  k.c[1] = rho * line.length / line.area;
  k.c[2] = line.area * line.length / (rho * line.wave_speed * line.wave_speed);
  k.c[3] = line.area;
  return k;
}

void ElementKind<DistributedLineElement>::timeScales(const DistributedLineElement& line,
                                                     const std::string& w,
                                                     std::vector<TimeScale>& out) {
  if (line.length > 0.0 && line.wave_speed > 0.0)
    out.push_back({line.length / line.wave_speed, w + ".length / wave_speed"});
}

Matrix2cd ElementKind<DistributedLineElement>::transfer(const SweepElement& e, Complex s) {
  const Complex series = e.c[0] + s * e.c[1];  // R + sL
  const Complex shunt = s * e.c[2];            // sC
  const Complex w = std::sqrt(series * shunt);
  const Complex ch = std::cosh(w);
  const Complex sc = sinhc(w);
  return makeMatrix(ch, -series * sc, -shunt * sc, ch);
}

// As s -> +inf along the real axis the line is matched (finite input impedance): it grounds
// the order-s pressure at both its ends.
void ElementKind<DistributedLineElement>::leadingOrder(LeadingOrderBuilder& b,
                                                       const DistributedLineElement& /*line*/,
                                                       const DuctMotion& /*motion*/) {
  b.ground();
}

void ElementKind<DistributedLineElement>::stateSpace(StateStation& /*st*/,
                                                     const DistributedLineElement& /*line*/,
                                                     const DuctMotion& /*motion*/,
                                                     const std::string& tag) {
  throw InternalError(tag + ": a distributed line has no finite state space (not lumped)");
}

std::optional<DistributedLineElement> ElementKind<DistributedLineElement>::read(
    const io::NodeView& e, const ReadContext& /*context*/) {
  DistributedLineElement l;
  l.length = e.requiredNumber("length", io::Check::kPositive);
  l.area = e.requiredNumber("area", io::Check::kPositive);
  l.wave_speed = e.requiredNumber("wave_speed", io::Check::kPositive);
  l.resistance = e.numberOr("resistance", 0.0, io::Check::kNonNegative);
  return l;
}

}  // namespace lvstab::propulsion::detail
