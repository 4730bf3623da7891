#include "lvstab/io/diagnostics.h"

#include <algorithm>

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
std::string joinProblems(const std::vector<Problem>& problems, std::size_t total_count) {
  const std::size_t total = std::max(total_count, problems.size());
  std::string text;
  if (total > 1) text = fmt::format("{} problems in the model:\n", total);
  const std::size_t shown = std::min(problems.size(), kMaxReportedProblems);
  for (std::size_t i = 0; i < shown; ++i) {
    if (i > 0) text += "\n";
    text += problems[i].format();
  }
  if (total > shown) text += fmt::format("\n... and {} more", total - shown);
  return text;
}
}  // namespace

ModelFileError::ModelFileError(std::vector<Problem> problems, std::size_t total_count)
    : InputError(joinProblems(problems, total_count)),
      problems_(std::move(problems)),
      total_count_(std::max(total_count, problems_.size())) {}

void Diagnostics::throwIfAny() const {
  if (count_ > 0) throw ModelFileError(problems_, count_);
}

}  // namespace lvstab::io
