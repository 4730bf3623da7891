// lvstab — the shared status of a loop analysis (lvstab/core/status.h).
#include "lvstab/flight/loop_analysis.h"

namespace lvstab::flight {

const char* toString(AnalysisStatus status) { return analysisStatusName(status); }

Status LoopAnalysis::outcome() const {
  switch (status) {
    case AnalysisStatus::kOk:
      return Status::success();
    case AnalysisStatus::kStabilityDisagreement:
    case AnalysisStatus::kNyquistUnresolved:
      return {StatusCode::kIncomplete, toString(status),
              "the closed-loop stability is not proven: the Nyquist count and the eigenvalues "
              "must agree"};
    case AnalysisStatus::kNyquistIterationLimit:
      return {StatusCode::kNotConverged, toString(status),
              "the Nyquist count is not trusted: the phase tracking used up its budget"};
  }
  return {StatusCode::kFailed, "unknown"};
}

}  // namespace lvstab::flight
