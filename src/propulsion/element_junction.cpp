// lvstab — the symmetric junction (element_junction_internal.h).
#include <fmt/format.h>

#include "element_junction_internal.h"
#include "lvstab/io/document.h"

namespace lvstab::propulsion::detail {

Coefficients ElementKind<JunctionElement>::prepare(JunctionElement& element,
                                                   const PrepareContext& /*context*/,
                                                   const std::string& w) {
  if (element.branches < 1) {
    throw InputError(
        fmt::format("{}.branches: expected an integer >= 1, found {}", w, element.branches));
  }
  Coefficients k;
  k.count = element.branches;
  k.branches = element.branches;
  k.c[0] = 1.0 / element.branches;
  return k;
}

void ElementKind<JunctionElement>::leadingOrder(LeadingOrderBuilder& b,
                                                const JunctionElement& element,
                                                const DuctMotion& /*motion*/) {
  b.flowScale(1.0 / element.branches);
}

void ElementKind<JunctionElement>::stateSpace(StateStation& st, const JunctionElement& element,
                                              const DuctMotion& /*motion*/,
                                              const std::string& /*tag*/) {
  st.q *= 1.0 / element.branches;
}

namespace {
constexpr long long kMaxBranches = 1000;
}  // namespace

std::optional<JunctionElement> ElementKind<JunctionElement>::read(const io::NodeView& e,
                                                                  const ReadContext& /*context*/) {
  return JunctionElement{static_cast<int>(e.requiredInteger("branches", 1, kMaxBranches))};
}

}  // namespace lvstab::propulsion::detail
