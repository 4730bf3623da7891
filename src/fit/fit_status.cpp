// lvstab — the shared status of a fit and of an order search (lvstab/core/status.h).
#include <fmt/format.h>

#include "lvstab/fit/order_selection.h"
#include "lvstab/fit/vector_fit.h"

namespace lvstab::fit {

Status VectorFitSummary::outcome() const {
  switch (status) {
    case VectorFitStatus::kConverged:
      return Status::success(toString(status));
    case VectorFitStatus::kToleranceNotReached:
      return {StatusCode::kTargetNotMet, toString(status), message};
    case VectorFitStatus::kMaxIterations:
      return {StatusCode::kNotConverged, toString(status), message};
    case VectorFitStatus::kIllConditioned:
      return {StatusCode::kFailed, toString(status), message};
  }
  return {StatusCode::kFailed, "unknown", message};
}

Status OrderSelectionResult::outcome() const {
  const Status fit_status = fit.summary.outcome();
  if (!fit_status.isUsable() || target_reached) return fit_status;
  const std::string detail = noise_floor ? "noise floor" : "tolerance not reached";
  const std::string why =
      noise_floor ? fmt::format("the error stopped improving with order at order {} ({:.3g}): {}",
                                noise_floor_order, noise_floor_error, reason)
                  : reason;
  return {StatusCode::kTargetNotMet, detail, why};
}

}  // namespace lvstab::fit
