// lvstab flight — a scalar given as a constant or as a table over flight time.
//
// In a model file any scalar of the `flight` section may be written as a number or as
//   {time: [t0, t1, ...], value: [v0, v1, ...]}
// (times in s, strictly increasing, linear interpolation between the points). Asking for
// a time outside the table is an input error that names the field path.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace lvstab::flight {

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
  [[nodiscard]] const std::vector<double>& times() const { return time_s_; }
  [[nodiscard]] const std::vector<double>& values() const { return values_; }
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  std::vector<double> time_s_;
  std::vector<double> values_;  // one value for a constant
  std::string path_;
  std::string file_;
};

}  // namespace lvstab::flight
