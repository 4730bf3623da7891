#include "lvstab/flight/schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::flight {

Scheduled Scheduled::constant(double value, std::string path) {
  Scheduled s;
  s.values_ = {value};
  s.path_ = std::move(path);
  return s;
}

Scheduled Scheduled::table(std::vector<double> time_s, std::vector<double> values, std::string path,
                           std::string file) {
  const std::string where = file.empty() ? path : file + ": " + path;
  if (time_s.size() != values.size()) {
    throw InputError(fmt::format("{}: time and value tables differ in length: {} times, {} values",
                                 where, time_s.size(), values.size()));
  }
  if (time_s.empty()) throw InputError(fmt::format("{}: empty table", where));
  for (std::size_t i = 1; i < time_s.size(); ++i) {
    if (!(time_s[i] > time_s[i - 1])) {
      throw InputError(
          fmt::format("{}: times must be strictly increasing: time[{}] = {} after time[{}] = {}",
                      where, i, time_s[i], i - 1, time_s[i - 1]));
    }
  }
  Scheduled s;
  if (time_s.size() > 1) s.time_s_ = std::move(time_s);
  s.values_ = std::move(values);
  s.path_ = std::move(path);
  s.file_ = std::move(file);
  return s;
}

double Scheduled::at(double time_s) const {
  if (values_.empty()) throw InternalError("Scheduled::at on an empty value (" + path_ + ")");
  if (!isTable()) return values_.front();
  const double t0 = time_s_.front();
  const double t1 = time_s_.back();
  // A relative slack of 1e-12 of the span accepts the end points given in decimal.
  const double slack = 1e-12 * std::max(1.0, t1 - t0);
  if (!(time_s >= t0 - slack && time_s <= t1 + slack)) {
    const std::string where = file_.empty() ? path_ : file_ + ": " + path_;
    throw InputError(
        fmt::format("{}: flight time {} s is outside the table [{}, {}] s", where, time_s, t0, t1));
  }
  const double t = std::clamp(time_s, t0, t1);
  const auto it = std::upper_bound(time_s_.begin(), time_s_.end(), t);
  std::size_t i = static_cast<std::size_t>(std::distance(time_s_.begin(), it));
  if (i >= time_s_.size()) return values_.back();
  if (i == 0) return values_.front();
  const double w = (t - time_s_[i - 1]) / (time_s_[i] - time_s_[i - 1]);
  return values_[i - 1] + w * (values_[i] - values_[i - 1]);
}

std::pair<double, double> Scheduled::timeRange() const {
  if (!isTable()) {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  return {time_s_.front(), time_s_.back()};
}

}  // namespace lvstab::flight
