#include "lvstab/io/schedule.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::io {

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

namespace {
/// A relative slack of 1e-12 of the span accepts the end points given in decimal.
double endSlack(double t0, double t1) { return 1e-12 * std::max(1.0, t1 - t0); }
}  // namespace

bool Scheduled::covers(double time_s) const {
  if (!isTable()) return true;
  const double t0 = time_s_.front();
  const double t1 = time_s_.back();
  const double slack = endSlack(t0, t1);
  return time_s >= t0 - slack && time_s <= t1 + slack;
}

double Scheduled::at(double time_s) const {
  if (values_.empty()) throw InternalError("Scheduled::at on an empty value (" + path_ + ")");
  if (!isTable()) return values_.front();
  const double t0 = time_s_.front();
  const double t1 = time_s_.back();
  if (!covers(time_s)) {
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

}  // namespace lvstab::io

namespace lvstab::io {

bool isScheduleTable(const NodeView& node) { return !node.isAbsent() && node.isMap(); }

namespace {

/// The numbers of the list `key` of a table; an element that is not a number (a nested
/// table, a list) is a problem.
std::vector<double> tableList(const NodeView& table, const char* key, Check check) {
  std::vector<double> out;
  const NodeView list = table.child(key);
  if (list.isAbsent()) return out;
  for (const NodeView& e : list.elements()) {
    if (!e.isScalar()) {
      e.problem(fmt::format("expected {} (a table lists plain numbers), found {}", checkText(check),
                            e.describe()));
      out.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    out.push_back(e.asNumber(check));
  }
  return out;
}

bool allFinite(const std::vector<double>& x) {
  return std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

Scheduled readScheduled(const NodeView& node, Check check) {
  if (!isScheduleTable(node)) {
    const double v = node.asNumber(check);
    return Scheduled::constant(std::isfinite(v) ? v : 0.0, node.path());
  }
  node.allowOnlyKeys({"time", "value"});
  const std::vector<double> t = tableList(node, "time", Check::kAny);
  const std::vector<double> v = tableList(node, "value", check);
  if (!node.has("time") || !node.has("value")) return Scheduled::constant(0.0, node.path());
  if (t.size() != v.size()) {
    node.problem(fmt::format("time and value must have the same length: {} times, {} values",
                             t.size(), v.size()));
    return Scheduled::constant(0.0, node.path());
  }
  if (t.empty()) {
    node.problem("empty table");
    return Scheduled::constant(0.0, node.path());
  }
  if (!allFinite(t) || !allFinite(v)) return Scheduled::constant(0.0, node.path());
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (!(t[i] > t[i - 1])) {
      node.problemAt("time", fmt::format("times must be strictly increasing: time[{}] = {} "
                                         "after time[{}] = {}",
                                         i, t[i], i - 1, t[i - 1]));
      return Scheduled::constant(0.0, node.path());
    }
  }
  return Scheduled::table(t, v, node.path(), node.file());
}

}  // namespace lvstab::io
