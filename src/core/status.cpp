// lvstab — the shared result status (see lvstab/core/status.h).
#include "lvstab/core/status.h"

#include <utility>

namespace lvstab {

const char* toString(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kWarning:
      return "warning";
    case StatusCode::kTargetNotMet:
      return "target not met";
    case StatusCode::kIncomplete:
      return "incomplete";
    case StatusCode::kNotConverged:
      return "not converged";
    case StatusCode::kFailed:
      return "failed";
  }
  return "unknown";
}

Status::Status(StatusCode code, std::string detail, std::string message)
    : code_(code), detail_(std::move(detail)), message_(std::move(message)) {}

Status Status::success(std::string detail) { return {StatusCode::kOk, std::move(detail)}; }

bool Status::isUsable() const {
  return code_ == StatusCode::kOk || code_ == StatusCode::kWarning ||
         code_ == StatusCode::kTargetNotMet;
}

std::string Status::briefReport() const {
  std::string text = toString(code_);
  if (!detail_.empty() && detail_ != text) text += " (" + detail_ + ")";
  if (!message_.empty()) text += ": " + message_;
  return text;
}

Status Status::worse(const Status& other) const {
  return static_cast<int>(other.code_) > static_cast<int>(code_) ? other : *this;
}

}  // namespace lvstab
