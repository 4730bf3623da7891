#include "lvstab/model/scheduled_vehicle.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/model/vehicle_file.h"
#include "vehicle_read.h"

namespace lvstab::model {

namespace {

/// Knots closer than this fraction of the range are one knot.
constexpr double kKnotMergeFraction = 1e-12;

/// The sections whose tables make the vehicle scheduled (flight keeps its own tables).
bool isPogoSection(const std::string& path) {
  return path.starts_with("structure") || path.starts_with("propulsion") ||
         path.starts_with("pogo");
}

std::pair<double, double> commonRange(const std::vector<io::ScheduleRecord>& fields,
                                      const std::string& source) {
  const io::ScheduleRecord* first_end = &fields.front();
  const io::ScheduleRecord* last_start = &fields.front();
  for (const io::ScheduleRecord& f : fields) {
    if (f.time_s.front() > last_start->time_s.front()) last_start = &f;
    if (f.time_s.back() < first_end->time_s.back()) first_end = &f;
  }
  const double t0 = last_start->time_s.front();
  const double t1 = first_end->time_s.back();
  if (!(t0 <= t1)) {
    throw InputError(fmt::format(
        "{}: the tables over time do not overlap: {} starts at {} s, after {} ends at {} s", source,
        last_start->path, t0, first_end->path, t1));
  }
  return {t0, t1};
}

std::vector<double> knotsInside(const std::vector<io::ScheduleRecord>& fields,
                                std::pair<double, double> range) {
  std::vector<double> knots = {range.first, range.second};
  for (const io::ScheduleRecord& f : fields) {
    for (double t : f.time_s) {
      if (t > range.first && t < range.second) knots.push_back(t);
    }
  }
  std::sort(knots.begin(), knots.end());
  const double merge = kKnotMergeFraction * std::max(1.0, range.second - range.first);
  knots.erase(std::unique(knots.begin(), knots.end(),
                          [merge](double a, double b) { return b - a <= merge; }),
              knots.end());
  return knots;
}

}  // namespace

ScheduledVehicle ScheduledVehicle::fromDocument(std::shared_ptr<const io::Document> document) {
  ScheduledVehicle sv;
  sv.source_ = document->fileName();
  sv.document_ = std::move(document);
  const io::Document collect = sv.document_->collectingSchedules();
  (void)detail::readVehicle(collect);  // every table read and checked
  for (const io::ScheduleRecord& r : collect.schedules()) {
    // A field read twice (pogo.fmax_hz also sets the lumping band of propulsion) counts once.
    const bool seen = std::any_of(sv.fields_.begin(), sv.fields_.end(),
                                  [&r](const io::ScheduleRecord& f) { return f.path == r.path; });
    if (isPogoSection(r.path) && r.time_s.size() > 1 && !seen) sv.fields_.push_back(r);
  }
  if (sv.fields_.empty()) {
    // No table over time (one-point tables are constants): the plain vehicle, read again at
    // one time so that the checks collecting skipped (the pump's inlet pressure inside its
    // tables) are made.
    sv.plain_ = detail::readVehicle(sv.document_->atTime(0.0));
    const double inf = std::numeric_limits<double>::infinity();
    sv.range_s_ = {-inf, inf};
    return sv;
  }
  sv.range_s_ = commonRange(sv.fields_, sv.source_);
  sv.knots_s_ = knotsInside(sv.fields_, sv.range_s_);
  for (double t : sv.knots_s_) (void)sv.at(t);  // the cross-checks at every knot
  return sv;
}

ScheduledVehicle ScheduledVehicle::load(const std::filesystem::path& path) {
  return fromDocument(openVehicleFile(path));
}

ScheduledVehicle ScheduledVehicle::loadText(const std::string& text, const std::string& name) {
  return fromDocument(openVehicleText(text, name));
}

std::vector<std::string> ScheduledVehicle::scheduledFields() const {
  std::vector<std::string> out;
  out.reserve(fields_.size());
  for (const io::ScheduleRecord& f : fields_) out.push_back(f.path);
  return out;
}

Vehicle ScheduledVehicle::at(double time_s) const {
  if (plain_) return *plain_;
  const double slack = kKnotMergeFraction * std::max(1.0, range_s_.second - range_s_.first);
  if (!(time_s >= range_s_.first - slack && time_s <= range_s_.second + slack)) {
    throw InputError(fmt::format(
        "{}: flight time {} s is outside the model's tables [{}, {}] s (the range where every "
        "table over time of structure, propulsion and pogo is defined)",
        source_, time_s, range_s_.first, range_s_.second));
  }
  const double t = std::clamp(time_s, range_s_.first, range_s_.second);
  return detail::readVehicle(document_->atTime(t));
}

}  // namespace lvstab::model
