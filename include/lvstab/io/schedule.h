// lvstab io — a scalar of a model file given as a constant or as a table over flight time.
//
// In a model file a scalar of the `structure`, `propulsion`, `pogo` and `flight` sections may
// be written as a number or as
//   {time: [t0, t1, ...], value: [v0, v1, ...]}
// (times in s, strictly increasing, linear interpolation between the points; one point is a
// constant). Every time and every value is range-checked like the number it stands for (the
// entry of the field for `value[i]`, `<section>.time[]` for `time[i]`, lvstab/io/ranges.h).
// Asking for a time outside the table is an input error that names the field path.
//
// One implementation for every section: readScheduled() reads and validates a table (the
// flight reader keeps the table; NodeView::asNumber() evaluates it at the Document's time,
// see Document::atTime()).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "lvstab/io/document.h"

namespace lvstab::io {

class Scheduled {
 public:
  Scheduled() = default;
  /// A constant value; `path` is the field path used in messages.
  static Scheduled constant(double value, std::string path = {});
  /// A table; times must be strictly increasing and the sizes equal (InputError otherwise).
  static Scheduled table(std::vector<double> time_s, std::vector<double> values, std::string path,
                         std::string file = {});

  [[nodiscard]] bool isTable() const { return time_s_.size() > 1; }
  /// The value at `time_s`: linear interpolation. Throws InputError naming the field path
  /// when the time is outside the table.
  [[nodiscard]] double at(double time_s) const;
  /// [first, last] time of the table; (-inf, inf) for a constant.
  [[nodiscard]] std::pair<double, double> timeRange() const;
  /// True when `time_s` is inside timeRange() (with the slack at() accepts).
  [[nodiscard]] bool covers(double time_s) const;
  [[nodiscard]] const std::vector<double>& times() const { return time_s_; }
  [[nodiscard]] const std::vector<double>& values() const { return values_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::vector<double> time_s_;
  std::vector<double> values_;  // one value for a constant
  std::string path_;
  std::string file_;
};

/// True when `node` is written as a table (a map) where a number is expected.
[[nodiscard]] bool isScheduleTable(const NodeView& node);

/// A number or a table {time: [...], value: [...]} at `node`, every value checked with `check`
/// and the range of its field, the times finite, strictly increasing and as many as the
/// values. Problems are recorded at the node (field path `...value[i]`, `...time`) and a
/// constant 0 is returned in their place.
[[nodiscard]] Scheduled readScheduled(const NodeView& node, Check check = Check::kAny);

/// "a finite number", "a number > 0", ... for messages; passes() applies the check.
[[nodiscard]] const char* checkText(Check check);
[[nodiscard]] bool passes(double value, Check check);

}  // namespace lvstab::io
