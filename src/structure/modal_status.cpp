// lvstab — the shared status of a modal analysis (lvstab/core/status.h).
#include "lvstab/structure/modal_analysis.h"

namespace lvstab::structure {

Status ModalResult::outcome() const {
  switch (status) {
    case ModalStatus::kConverged:
      return Status::success(toString(status));
    case ModalStatus::kNotConverged:
    case ModalStatus::kInaccurate:
      return {StatusCode::kNotConverged, toString(status), message};
    case ModalStatus::kFailed:
      return {StatusCode::kFailed, toString(status), message};
  }
  return {StatusCode::kFailed, "unknown", message};
}

}  // namespace lvstab::structure
