// lvstab — reading YAML or JSON model files with field paths and line numbers.
//
// A model file is parsed once into a Document; readers walk it through NodeView, which
// knows its field path (`structure.springs[3].between[1]`) and its line in the file.
// Every accessor that finds a problem records it in the Document's Diagnostics and
// returns a harmless placeholder so that reading goes on and every problem is reported;
// the caller throws at the end with Document::throwIfProblems().
//
// Example:
//   io::Document doc = io::Document::loadFile("vehicle.yaml");
//   io::NodeView s = doc.root().child("structure");
//   s.allowOnlyKeys({"nodes", "springs", "damping"});
//   for (const io::NodeView& n : s.child("nodes").elements()) {
//     std::string id = n.requiredString("id");
//     double mass_kg = n.requiredNumber("mass", io::Check::kPositive);
//   }
//   doc.throwIfProblems();
#pragma once

#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lvstab/io/diagnostics.h"

namespace lvstab::io {

/// Range checks applied to numbers. Every number must be finite in any case.
enum class Check {
  kAny,          ///< any finite number
  kPositive,     ///< > 0
  kNonNegative,  ///< >= 0
  kFraction,     ///< in [0, 1]
  kBelowOne,     ///< in [0, 1) (e.g. damping ratios of stable modes may be given as < 1)
};

class Document;

/// The parser's node behind a NodeView: opaque, defined in src/io (the parser stays out of the
/// API).
struct ParsedNode;

/// A view of one node of a Document, with its field path. Cheap to copy.
class NodeView {
 public:
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] SourceLocation location() const;
  [[nodiscard]] const std::string& file() const;
  [[nodiscard]] bool isMap() const;
  [[nodiscard]] bool isSequence() const;
  [[nodiscard]] bool isScalar() const;
  [[nodiscard]] bool isNull() const;
  /// True for the placeholder returned by child() when the key is missing.
  [[nodiscard]] bool isAbsent() const { return absent_; }
  [[nodiscard]] bool has(std::string_view key) const;
  [[nodiscard]] std::size_t size() const;

  /// Records a problem at this node.
  void problem(const std::string& message) const;
  /// Records a problem at the child `key` (at this node if the child is absent).
  void problemAt(std::string_view key, const std::string& message) const;

  /// Records "unknown key" for every key of this map that is not listed.
  /// Records "expected a map" when this node is not a map. Returns false on any problem.
  bool allowOnlyKeys(std::initializer_list<std::string_view> keys) const;
  bool allowOnlyKeys(const std::vector<std::string>& keys) const;

  /// The child `key`; records "missing required field" when absent.
  [[nodiscard]] NodeView child(std::string_view key) const;
  /// The child `key`, or nullopt when absent (no problem recorded).
  [[nodiscard]] std::optional<NodeView> optionalChild(std::string_view key) const;
  /// The elements of a sequence; records "expected a list" otherwise.
  [[nodiscard]] std::vector<NodeView> elements() const;
  /// The keys of a map, in file order.
  [[nodiscard]] std::vector<std::string> keys() const;

  // --- Values of this node ---------------------------------------------------------
  [[nodiscard]] double asNumber(Check check = Check::kAny) const;  ///< NaN on a problem
  [[nodiscard]] long long asInteger(long long min_value, long long max_value) const;
  [[nodiscard]] std::string asString() const;  ///< "" on a problem
  [[nodiscard]] bool asBool() const;
  [[nodiscard]] std::vector<double> asNumberList(Check check = Check::kAny) const;

  // --- Values of children, by key --------------------------------------------------
  [[nodiscard]] double requiredNumber(std::string_view key, Check check = Check::kAny) const;
  [[nodiscard]] std::optional<double> optionalNumber(std::string_view key,
                                                     Check check = Check::kAny) const;
  [[nodiscard]] double numberOr(std::string_view key, double default_value,
                                Check check = Check::kAny) const;
  [[nodiscard]] long long requiredInteger(std::string_view key, long long min_value,
                                          long long max_value) const;
  [[nodiscard]] long long integerOr(std::string_view key, long long default_value,
                                    long long min_value, long long max_value) const;
  [[nodiscard]] std::string requiredString(std::string_view key) const;
  [[nodiscard]] std::optional<std::string> optionalString(std::string_view key) const;
  [[nodiscard]] std::string stringOr(std::string_view key, std::string default_value) const;
  /// One of `choices`; records "expected one of ..." otherwise.
  [[nodiscard]] std::string requiredChoice(std::string_view key,
                                           std::initializer_list<std::string_view> choices) const;
  [[nodiscard]] std::string choiceOr(std::string_view key, std::string default_value,
                                     std::initializer_list<std::string_view> choices) const;
  /// The same, with the choices of a table (io::modelChoices).
  [[nodiscard]] std::string requiredChoice(std::string_view key,
                                           const std::vector<std::string>& choices) const;
  [[nodiscard]] std::string choiceOr(std::string_view key, std::string default_value,
                                     const std::vector<std::string>& choices) const;
  [[nodiscard]] bool boolOr(std::string_view key, bool default_value) const;
  [[nodiscard]] std::vector<double> requiredNumberList(std::string_view key,
                                                       Check check = Check::kAny) const;

  /// A path given in the file, resolved against the directory of the file.
  [[nodiscard]] std::filesystem::path requiredFilePath(std::string_view key) const;

  /// A short rendering of the value for "found ..." in messages: 'text' for a scalar (cut
  /// at 40 characters), "a list of N item(s)", "a map", "nothing (null)".
  [[nodiscard]] std::string describe() const;
  [[nodiscard]] const Document& document() const { return *document_; }

 private:
  friend class Document;
  /// Views are made by Document::root() and by the accessors above.
  NodeView(const Document* document, std::shared_ptr<const ParsedNode> node, std::string path,
           bool absent = false);
  [[nodiscard]] std::string childPath(std::string_view key) const;
  /// asNumber() of a table {time, value}, as the Document's ScheduleMode says.
  [[nodiscard]] double asScheduledNumber(Check check) const;
  const Document* document_;
  std::shared_ptr<const ParsedNode> node_;  // immutable, shared by copies
  std::string path_;
  bool absent_ = false;
};

/// How NodeView::asNumber() reads a number written as a table {time: [...], value: [...]}
/// (lvstab/io/schedule.h). The flight reader keeps its tables whole in every mode.
enum class ScheduleMode {
  kRefuse,   ///< a problem: the model is read for one time and no time was given (default)
  kCollect,  ///< validate the table, record it (Document::schedules()), read its first value
  kAtTime,   ///< the table's value at Document::scheduleTime() (linear interpolation)
};

/// A table met while reading in ScheduleMode::kCollect: its field path and its times.
struct ScheduleRecord {
  std::string path;
  std::vector<double> time_s;
};

/// A parsed model file (YAML, or JSON, which is read as YAML flow style).
class Document {
 public:
  /// Parses a file. Throws ModelFileError (with line and column) when the file cannot be
  /// read or is not well-formed YAML/JSON.
  static Document loadFile(const std::filesystem::path& path);
  /// Parses text; `name` is used in messages in place of a file name.
  static Document fromString(const std::string& text, const std::string& name);

  Document(Document&&) noexcept;
  Document& operator=(Document&&) noexcept;
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;
  ~Document();

  [[nodiscard]] NodeView root() const;
  /// The same parsed file with fresh diagnostics, reading every table at `time_s` (s).
  [[nodiscard]] Document atTime(double time_s) const;
  /// The same parsed file with fresh diagnostics, recording every table it reads.
  [[nodiscard]] Document collectingSchedules() const;
  [[nodiscard]] ScheduleMode scheduleMode() const { return schedule_mode_; }
  [[nodiscard]] double scheduleTime() const { return schedule_time_s_; }
  /// The tables read so far (ScheduleMode::kCollect), in reading order.
  [[nodiscard]] const std::vector<ScheduleRecord>& schedules() const { return *schedules_; }
  void recordSchedule(ScheduleRecord record) const { schedules_->push_back(std::move(record)); }
  [[nodiscard]] const std::string& fileName() const { return file_name_; }
  [[nodiscard]] std::filesystem::path directory() const;
  [[nodiscard]] Diagnostics& diagnostics() const { return *diagnostics_; }
  /// Throws ModelFileError when any problem was recorded.
  void throwIfProblems() const { diagnostics_->throwIfAny(); }

 private:
  Document(std::shared_ptr<const ParsedNode> root, std::string file_name);
  std::shared_ptr<const ParsedNode> root_;
  std::string file_name_;
  std::unique_ptr<Diagnostics> diagnostics_;
  ScheduleMode schedule_mode_ = ScheduleMode::kRefuse;
  double schedule_time_s_ = 0.0;
  std::unique_ptr<std::vector<ScheduleRecord>> schedules_;
};

}  // namespace lvstab::io
