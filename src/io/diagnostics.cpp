#include "lvstab/io/diagnostics.h"

#include <fmt/format.h>

namespace lvstab::io {

std::string Problem::format() const {
  std::string where = location.file;
  if (location.line > 0) {
    where += fmt::format(":{}:{}", location.line, location.column);
  }
  if (path.empty()) return fmt::format("{}: {}", where, message);
  return fmt::format("{}: {}: {}", where, path, message);
}

namespace {
std::string joinProblems(const std::vector<Problem>& problems) {
  std::string text;
  if (problems.size() > 1) text = fmt::format("{} problems in the model:\n", problems.size());
  for (std::size_t i = 0; i < problems.size(); ++i) {
    if (i > 0) text += "\n";
    text += problems[i].format();
  }
  return text;
}
}  // namespace

ModelFileError::ModelFileError(std::vector<Problem> problems)
    : InputError(joinProblems(problems)), problems_(std::move(problems)) {}

void Diagnostics::throwIfAny() const {
  if (!problems_.empty()) throw ModelFileError(problems_);
}

}  // namespace lvstab::io
