// lvstab — the accumulator (element_accumulator_internal.h).
#include <cmath>

#include "element_accumulator_internal.h"
#include "lvstab/io/document.h"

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

// With an inertance the branch draws Q = P / L_a at order s; without one it grounds P.
void ElementKind<AccumulatorElement>::leadingOrder(LeadingOrderBuilder& b,
                                                   const AccumulatorElement& element,
                                                   const DuctMotion& /*motion*/) {
  if (element.inertance > 0.0) {
    b.inductiveShunt(element.inertance);
  } else {
    b.ground();
  }
}

void ElementKind<AccumulatorElement>::stateSpace(StateStation& st,
                                                 const AccumulatorElement& element,
                                                 const DuctMotion& /*motion*/,
                                                 const std::string& tag) {
  if (element.inertance == 0.0 && element.resistance == 0.0) {
    st.shuntC(element.compliance, "at " + tag + " (accumulator)");
    return;
  }
  st.ensurePurePressure("at " + tag + " (accumulator)");
  const Eigen::Index qa = st.net.newVariable("flow into the accumulator " + tag);
  const Eigen::Index pa = st.net.newVariable("gas pressure of the accumulator " + tag);
  // L_a qa' = p - R_a qa - pa ;  C_a pa' = qa.
  Expr kvl = st.p;
  kvl.w(qa) -= element.resistance;
  kvl.wd(qa) -= element.inertance;
  kvl.w(pa) -= 1.0;
  st.net.addRow(kvl);
  Expr kcl = st.net.variable(qa);
  kcl.wd(pa) -= element.compliance;
  st.net.addRow(kcl);
  st.q.w(qa) -= 1.0;
}

std::optional<AccumulatorElement> ElementKind<AccumulatorElement>::read(
    const io::NodeView& e, const ReadContext& /*context*/) {
  AccumulatorElement a;
  a.compliance = e.requiredNumber("compliance", io::Check::kPositive);
  a.inertance = e.numberOr("inertance", 0.0, io::Check::kNonNegative);
  a.resistance = e.numberOr("resistance", 0.0, io::Check::kNonNegative);
  return a;
}

}  // namespace lvstab::propulsion::detail
