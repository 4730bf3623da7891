// lvstab — the compliance element (element_compliance_internal.h).
#include "element_compliance_internal.h"
#include "lvstab/io/document.h"

namespace lvstab::propulsion::detail {

Coefficients ElementKind<ComplianceElement>::prepare(ComplianceElement& element,
                                                     const PrepareContext& /*context*/,
                                                     const std::string& w) {
  requirePositive(element.compliance, w + ".compliance");
  Coefficients k;
  k.c[0] = element.compliance;
  return k;
}

void ElementKind<ComplianceElement>::leadingOrder(LeadingOrderBuilder& b,
                                                  const ComplianceElement& /*element*/,
                                                  const DuctMotion& /*motion*/) {
  b.ground();
}

void ElementKind<ComplianceElement>::stateSpace(StateStation& st, const ComplianceElement& element,
                                                const DuctMotion& /*motion*/,
                                                const std::string& tag) {
  st.shuntC(element.compliance, "at " + tag + " (compliance)");
}

std::optional<ComplianceElement> ElementKind<ComplianceElement>::read(
    const io::NodeView& e, const ReadContext& /*context*/) {
  return ComplianceElement{e.requiredNumber("compliance", io::Check::kPositive)};
}

}  // namespace lvstab::propulsion::detail
