// lvstab — the shared status and the reports of the POGO solver results
// (lvstab/core/status.h).
#include <sstream>

#include <fmt/format.h>

#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/direct_method.h"
#include "lvstab/pogo/exact_method.h"
#include "lvstab/pogo/fast_method.h"

namespace lvstab::pogo {

Status DirectResult::outcome() const {
  if (starts > 0 && converged_starts == 0) {
    return {StatusCode::kNotConverged, "no start converged",
            fmt::format("none of the {} Newton starts converged", starts)};
  }
  return {StatusCode::kWarning, "completeness not provable",
          "the direct method (Newton from a grid of starts) cannot prove that it found every "
          "root in the band; the exact method counts them (--method exact)"};
}

std::string DirectResult::briefReport() const {
  return fmt::format("direct: {} band root(s) from {} starts ({} converged, {} evaluations), {}",
                     roots.size(), starts, converged_starts, evaluations, outcome().briefReport());
}

std::string DirectResult::fullReport() const {
  std::ostringstream os;
  os << briefReport() << "\n";
  for (const Root& r : roots) {
    os << fmt::format("  s = {:.6g} {:+.6g}j rad/s ({:.4f} Hz, damping ratio {:.4g})\n", r.s.real(),
                      r.s.imag(), r.frequencyHz(), r.dampingRatio());
  }
  os << fmt::format("  time {:.3f} ms\n", 1e3 * seconds);
  return os.str();
}

Status ExactResult::outcome() const {
  const std::string name = toString(completeness.status);
  switch (completeness.status) {
    case CompletenessStatus::kComplete:
    case CompletenessStatus::kRecovered:
      if (not_converged > 0) {
        return {StatusCode::kNotConverged, "refinement not converged",
                fmt::format("{} band start(s) did not converge", not_converged)};
      }
      return Status::success(name);
    case CompletenessStatus::kNotChecked:
      return {StatusCode::kWarning, name, "the root count was not checked"};
    case CompletenessStatus::kMismatch:
    case CompletenessStatus::kContourFailed:
    case CompletenessStatus::kPoleUnconfirmed:
      return {StatusCode::kIncomplete, name,
              completeness.message.empty()
                  ? fmt::format("the argument principle counts {} root(s), {} found",
                                completeness.count, completeness.found)
                  : completeness.message};
  }
  return {StatusCode::kFailed, "unknown"};
}

std::string ExactResult::briefReport() const {
  return fmt::format("exact: {} root(s), count {} (W {} + P {}), found {}, {}", roots.size(),
                     completeness.count, completeness.winding, completeness.poles_inside,
                     completeness.found, outcome().briefReport());
}

std::string ExactResult::fullReport() const {
  std::ostringstream os;
  os << briefReport() << "\n";
  os << fmt::format(
      "  counting region Re [{:.6g}, {:.6g}], Im [{:.6g}, {:.6g}] rad/s, {} contour "
      "evaluations, {} recovered by search\n",
      completeness.region_re_min, completeness.region_re_max, completeness.region_im_min,
      completeness.region_im_max, completeness.contour_evaluations, completeness.recovered);
  os << fmt::format("  max band residual {:.2e}; refine {:.3f} ms, count {:.3f} ms\n",
                    max_band_residual, 1e3 * refine_seconds, 1e3 * completeness_seconds);
  for (const Root& r : roots) {
    os << fmt::format("  s = {:.6g} {:+.6g}j rad/s ({:.4f} Hz, damping ratio {:.4g})\n", r.s.real(),
                      r.s.imag(), r.frequencyHz(), r.dampingRatio());
  }
  return os.str();
}

Status FastResult::outcome() const {
  switch (status) {
    case FastStatus::kOk:
      return Status::success(toString(status));
    case FastStatus::kFitNotConverged:
    case FastStatus::kIllConditioned:
      return {StatusCode::kNotConverged, toString(status), message};
    case FastStatus::kEigenFailed:
      return {StatusCode::kFailed, toString(status), message};
  }
  return {StatusCode::kFailed, "unknown", message};
}

std::string FastResult::fullReport() const {
  std::ostringstream os;
  os << briefReport() << "\n";
  os << fmt::format(
      "  fit: {} samples, {} grid doubling(s), {} iteration(s); {} auxiliary DOFs\n"
      "  time: fit {:.3f} ms, eigenproblem {:.3f} ms\n",
      fit_samples, fit_refits, fit_iterations, augmented_dofs, 1e3 * fit_seconds,
      1e3 * eigen_seconds);
  return os.str();
}

Status PogoResult::outcome() const { return toStatus(status, message); }

Status toStatus(PogoStatus status, const std::string& message) {
  switch (status) {
    case PogoStatus::kOk:
      return Status::success(toString(status));
    case PogoStatus::kIncomplete:
      return {StatusCode::kIncomplete, toString(status), message};
    case PogoStatus::kNotConverged:
      return {StatusCode::kNotConverged, toString(status), message};
    case PogoStatus::kFailed:
      return {StatusCode::kFailed, toString(status), message};
  }
  return {StatusCode::kFailed, "unknown", message};
}

}  // namespace lvstab::pogo
