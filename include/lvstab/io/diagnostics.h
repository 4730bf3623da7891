// lvstab — the problems found while reading a model file.
//
// Readers record every problem they find (not only the first) with the file, the line
// and column, and the field path (e.g. `propulsion.feedline[3].area`), then call
// Diagnostics::throwIfAny(), which throws a ModelFileError listing them all.
#pragma once

#include <string>
#include <vector>

#include "lvstab/core/error.h"

namespace lvstab::io {

/// Where a value sits in a model file. line and column are 1-based; 0 when unknown.
struct SourceLocation {
  std::string file;
  int line = 0;
  int column = 0;
};

/// One problem: location, field path and a sentence saying what was expected and found.
struct Problem {
  SourceLocation location;
  std::string path;
  std::string message;

  /// `file:line:col: path: message`.
  [[nodiscard]] std::string format() const;
};

/// At most this many problems of one file are kept and printed; the rest are counted
/// ("... and N more"), so that a hostile file cannot produce gigabytes of messages.
inline constexpr std::size_t kMaxReportedProblems = 100;

/// Thrown when a model file has one or more problems. what() lists them, one a line, and
/// says how many more there were when `total_count` exceeds the problems listed.
class ModelFileError : public InputError {
 public:
  explicit ModelFileError(std::vector<Problem> problems, std::size_t total_count = 0);
  [[nodiscard]] const std::vector<Problem>& problems() const { return problems_; }
  /// Every problem found, including those not listed.
  [[nodiscard]] std::size_t totalCount() const { return total_count_; }

 private:
  std::vector<Problem> problems_;
  std::size_t total_count_ = 0;
};

/// Collects problems while a file is read: keeps the first kMaxReportedProblems and
/// counts the rest.
class Diagnostics {
 public:
  void add(Problem problem) {
    if (problems_.size() < kMaxReportedProblems) problems_.push_back(std::move(problem));
    ++count_;
  }
  [[nodiscard]] bool empty() const { return count_ == 0; }
  /// Every problem recorded, including those not kept.
  [[nodiscard]] std::size_t count() const { return count_; }
  /// The first kMaxReportedProblems problems.
  [[nodiscard]] const std::vector<Problem>& problems() const { return problems_; }
  /// Throws ModelFileError when any problem was recorded.
  void throwIfAny() const;

 private:
  std::vector<Problem> problems_;
  std::size_t count_ = 0;
};

}  // namespace lvstab::io
