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

/// Thrown when a model file has one or more problems. what() lists them, one a line.
class ModelFileError : public InputError {
 public:
  explicit ModelFileError(std::vector<Problem> problems);
  [[nodiscard]] const std::vector<Problem>& problems() const { return problems_; }

 private:
  std::vector<Problem> problems_;
};

/// Collects problems while a file is read.
class Diagnostics {
 public:
  void add(Problem problem) { problems_.push_back(std::move(problem)); }
  [[nodiscard]] bool empty() const { return problems_.empty(); }
  [[nodiscard]] std::size_t count() const { return problems_.size(); }
  [[nodiscard]] const std::vector<Problem>& problems() const { return problems_; }
  /// Throws ModelFileError when any problem was recorded.
  void throwIfAny() const;

 private:
  std::vector<Problem> problems_;
};

}  // namespace lvstab::io
