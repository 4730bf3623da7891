// lvstab — a vehicle along the flight: a vehicle file whose scalars may be tables over time.
//
// Any scalar of the `structure`, `propulsion` and `pogo` sections may be written
//   {time: [t0, t1, ...], value: [v0, v1, ...]}
// (lvstab/io/schedule.h: the same rules, errors and range checks as the `flight` section).
// at(t) reads the file again with every table replaced by its value at t (linear
// interpolation), so it is exactly the frozen Vehicle a file holding those numbers would
// give, with every check loadVehicle() makes. The `flight` section keeps its own tables
// (flight::evaluate) and does not enter timeRange()/knotTimes().
//
//   const model::ScheduledVehicle sv = model::ScheduledVehicle::load("stage1_pogo_sweep.yaml");
//   const auto [t0, t1] = sv.timeRange();
//   for (double t = t0; t <= t1; t += 1.0) {
//     const model::Vehicle v = sv.at(t);
//     const pogo::VehicleAnalysis a = pogo::analyze(v);   // lvstab/model/pogo_analysis.h
//   }
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lvstab/io/document.h"
#include "lvstab/model/vehicle.h"

namespace lvstab::model {

class ScheduledVehicle {
 public:
  /// Reads a vehicle file and checks every table (times, values, ranges, overlap of the
  /// tables' time ranges) and the whole vehicle at every knot time. Throws
  /// io::ModelFileError listing the problems, ModelInconsistencyError or InputError.
  static ScheduledVehicle load(const std::filesystem::path& path);
  /// The same from text (for tests); `name` stands for the file name in messages.
  static ScheduledVehicle loadText(const std::string& text, const std::string& name);

  /// True when a scalar of structure, propulsion or pogo is a table.
  [[nodiscard]] bool isScheduled() const { return !fields_.empty(); }
  /// The times at which every table is defined: [latest first time, earliest last time] (s);
  /// (-inf, inf) when not scheduled.
  [[nodiscard]] std::pair<double, double> timeRange() const { return range_s_; }
  /// Every table's times inside timeRange(), sorted, each once, with both ends of the range;
  /// empty when not scheduled. Between two knots every scalar is linear in time.
  [[nodiscard]] std::vector<double> knotTimes() const { return knots_s_; }
  /// The field paths of the tables, in file order (e.g. "structure.nodes[5].mass").
  [[nodiscard]] std::vector<std::string> scheduledFields() const;
  /// The frozen vehicle at `time_s` (the plain vehicle when not scheduled). Throws InputError
  /// naming the range when `time_s` is outside timeRange(), and as loadVehicle() does when
  /// the interpolated vehicle is invalid.
  [[nodiscard]] Vehicle at(double time_s) const;
  /// The file it was read from (named in messages).
  [[nodiscard]] const std::string& source() const { return source_; }

 private:
  static ScheduledVehicle fromDocument(std::shared_ptr<const io::Document> document);
  std::shared_ptr<const io::Document> document_;
  std::optional<Vehicle> plain_;  // when not scheduled
  std::vector<io::ScheduleRecord> fields_;
  std::pair<double, double> range_s_;
  std::vector<double> knots_s_;
  std::string source_;
};

}  // namespace lvstab::model
