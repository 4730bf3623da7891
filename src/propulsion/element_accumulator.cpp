// lvstab — the accumulator (element_accumulator_internal.h).
#include <cmath>

#include "element_accumulator_internal.h"

namespace lvstab::propulsion::detail {

Coefficients ElementKind<AccumulatorElement>::prepare(AccumulatorElement& element,
                                                      const PrepareContext& /*context*/,
                                                      const std::string& w) {
  requirePositive(element.compliance, w + ".compliance");
  requireNonNegative(element.inertance, w + ".inertance");
  requireNonNegative(element.resistance, w + ".resistance");
  Coefficients k;
  k.c[0] = element.compliance;
  k.c[1] = element.resistance * element.compliance;  // R_a C_a
  k.c[2] = element.inertance * element.compliance;   // L_a C_a
  return k;
}

void ElementKind<AccumulatorElement>::timeScales(const AccumulatorElement& element,
                                                 const std::string& w,
                                                 std::vector<TimeScale>& out) {
  const double rc = element.resistance * element.compliance;
  const double lc = element.inertance * element.compliance;
  if (rc > 0.0) out.push_back({rc, w + ".resistance x compliance"});
  if (lc > 0.0) out.push_back({std::sqrt(lc), "sqrt(" + w + ".inertance x compliance)"});
}

}  // namespace lvstab::propulsion::detail
