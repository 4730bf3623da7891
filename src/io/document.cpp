#include "lvstab/io/document.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <unordered_set>
#include <utility>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <yaml-cpp/depthguard.h>

#include "lvstab/io/limits.h"
#include "lvstab/io/ranges.h"
#include "lvstab/io/schedule.h"

namespace lvstab::io {

struct ParsedNode {
  YAML::Node node;
};

namespace {

std::shared_ptr<const ParsedNode> wrap(const YAML::Node& node) {
  return std::make_shared<const ParsedNode>(ParsedNode{node});
}

/// A short rendering of a node for "found ..." in messages.
std::string describeNode(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing (null)";
  if (node.IsScalar()) {
    std::string text = node.Scalar();
    if (text.size() > 40) text = text.substr(0, 37) + "...";
    return "'" + text + "'";
  }
  if (node.IsSequence()) return fmt::format("a list of {} item(s)", node.size());
  if (node.IsMap()) return "a map";
  return "an unreadable value";
}

/// True when the model says `allow_implausible: true` at its top level (its type is
/// checked with the top-level keys).
bool allowsImplausible(const NodeView& root) {
  if (!root.isMap() || !root.has("allow_implausible")) return false;
  const NodeView flag = root.child("allow_implausible");
  if (!flag.isScalar()) return false;
  const std::string text = flag.describe();  // the scalar in quotes
  return text == "'true'" || text == "'True'" || text == "'TRUE'";
}

/// " kg", or nothing for a dimensionless field.
std::string unitSuffix(const FieldRange& f) {
  return f.unit == "1" ? std::string() : " " + std::string(f.unit);
}

std::string rangeText(const FieldRange& f) {
  return fmt::format("{}{:g}, {:g}]{}", f.valid_min_exclusive ? "(" : "[", f.valid_min, f.valid_max,
                     unitSuffix(f));
}

/// Records a problem and returns false when `value` is subnormal or outside the valid or
/// (unless the model allows it) the plausible range of its field (lvstab/io/ranges.h).
bool checkFieldRange(const NodeView& view, double value, const std::string& found) {
  if (value != 0.0 && std::abs(value) < std::numeric_limits<double>::min()) {
    view.problem("expected a normal number, found the subnormal " + found +
                 " (below 2.2e-308: no model quantity is that small)");
    return false;
  }
  const FieldRange* f = findRange(view.path());
  if (f == nullptr) return true;
  const bool above_min = f->valid_min_exclusive ? value > f->valid_min : value >= f->valid_min;
  if (!above_min || value > f->valid_max) {
    view.problem(fmt::format("expected {} in {}, found {}", f->description, rangeText(*f), found));
    return false;
  }
  const bool plausible = value == 0.0 || (value >= f->plausible_min && value <= f->plausible_max);
  if (!plausible && !allowsImplausible(view.document().root())) {
    view.problem(fmt::format(
        "{} is outside the plausible range [{:g}, {:g}]{} of the {}; if it is intended, set "
        "`allow_implausible: true` at the top of the file",
        found, f->plausible_min, f->plausible_max, unitSuffix(*f), f->description));
    return false;
  }
  return true;
}

/// A quoted scalar ('12', "12") is a string in YAML, never a number.
bool isQuoted(const YAML::Node& node) { return node.IsScalar() && node.Tag() == "!"; }

std::string joinChoices(const std::vector<std::string>& choices) {
  std::string text;
  for (const std::string& c : choices) {
    if (!text.empty()) text += ", ";
    text += "'" + std::string(c) + "'";
  }
  return text;
}

}  // namespace

const char* checkText(Check check) {
  switch (check) {
    case Check::kAny:
      return "a finite number";
    case Check::kPositive:
      return "a positive number";
    case Check::kNonNegative:
      return "a non-negative number";
    case Check::kFraction:
      return "a number in [0, 1]";
    case Check::kBelowOne:
      return "a number in [0, 1)";
  }
  return "a number";
}

bool passes(double value, Check check) {
  if (!std::isfinite(value)) return false;
  switch (check) {
    case Check::kAny:
      return true;
    case Check::kPositive:
      return value > 0.0;
    case Check::kNonNegative:
      return value >= 0.0;
    case Check::kFraction:
      return value >= 0.0 && value <= 1.0;
    case Check::kBelowOne:
      return value >= 0.0 && value < 1.0;
  }
  return false;
}

// ----------------------------------------------------------------------------- NodeView

NodeView::NodeView(const Document* document, std::shared_ptr<const ParsedNode> node,
                   std::string path, bool absent)
    : document_(document), node_(std::move(node)), path_(std::move(path)), absent_(absent) {}

bool NodeView::isMap() const { return node_->node.IsMap(); }
bool NodeView::isSequence() const { return node_->node.IsSequence(); }
bool NodeView::isScalar() const { return node_->node.IsScalar(); }
bool NodeView::isNull() const {
  return absent_ || !node_->node.IsDefined() || node_->node.IsNull();
}
std::size_t NodeView::size() const { return node_->node.size(); }
std::string NodeView::describe() const { return io::describeNode(node_->node); }

const std::string& NodeView::file() const { return document_->fileName(); }

SourceLocation NodeView::location() const {
  SourceLocation loc{document_->fileName(), 0, 0};
  if (node_->node.IsDefined()) {
    const YAML::Mark mark = node_->node.Mark();
    if (mark.line >= 0) {
      loc.line = mark.line + 1;
      loc.column = mark.column + 1;
    }
  }
  return loc;
}

bool NodeView::has(std::string_view key) const {
  if (absent_ || !node_->node.IsMap()) return false;
  for (const auto& item : node_->node) {
    if (item.first.IsScalar() && item.first.Scalar() == key) return true;
  }
  return false;
}

void NodeView::problem(const std::string& message) const {
  document_->diagnostics().add(Problem{location(), path_, message});
}

void NodeView::problemAt(std::string_view key, const std::string& message) const {
  if (has(key)) {
    child(key).problem(message);
  } else {
    NodeView(document_, node_, childPath(key), true).problem(message);
  }
}

std::string NodeView::childPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool NodeView::allowOnlyKeys(const std::vector<std::string>& keys) const {
  if (absent_) return false;  // already reported
  if (!node_->node.IsMap()) {
    problem("expected a map (key: value pairs), found " + describeNode(node_->node));
    return false;
  }
  bool ok = true;
  std::unordered_set<std::string> seen;
  const std::unordered_set<std::string> allowed_keys(keys.begin(), keys.end());
  std::string allowed;
  for (const auto& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
  for (const auto& item : node_->node) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : std::string("?");
    const NodeView key_view(document_, wrap(item.first), childPath(key));
    if (!seen.insert(key).second) {
      key_view.problem("duplicate key '" + key + "'");
      ok = false;
      continue;
    }
    if (allowed_keys.count(key) == 0) {
      key_view.problem(fmt::format("unknown key '{}' (allowed here: {})", key, allowed));
      ok = false;
    }
  }
  return ok;
}

bool NodeView::allowOnlyKeys(std::initializer_list<std::string_view> keys) const {
  std::vector<std::string> list;
  for (std::string_view k : keys) list.emplace_back(k);
  return allowOnlyKeys(list);
}

NodeView NodeView::child(std::string_view key) const {
  // A missing field is reported at the parent's line, under the child's path.
  NodeView missing(document_, node_, childPath(key), true);
  if (absent_) return missing;  // the parent's absence was reported already
  if (!node_->node.IsMap()) {
    if (!isNull()) {
      problem("expected a map (key: value pairs), found " + describeNode(node_->node));
    } else {
      missing.problem("missing required field '" + std::string(key) + "'");
    }
    return missing;
  }
  for (const auto& item : node_->node) {
    if (item.first.IsScalar() && item.first.Scalar() == key) {
      return NodeView(document_, wrap(item.second), childPath(key));
    }
  }
  missing.problem("missing required field '" + std::string(key) + "'");
  return missing;
}

std::optional<NodeView> NodeView::optionalChild(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<NodeView> NodeView::elements() const {
  std::vector<NodeView> out;
  if (absent_) return out;  // absence was reported by child()
  if (!node_->node.IsSequence()) {
    problem("expected a list, found " + describeNode(node_->node));
    return out;
  }
  out.reserve(node_->node.size());
  for (std::size_t i = 0; i < node_->node.size(); ++i) {
    out.push_back(NodeView(document_, wrap(node_->node[i]), path_ + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<std::string> NodeView::keys() const {
  std::vector<std::string> out;
  if (absent_ || !node_->node.IsMap()) return out;
  for (const auto& item : node_->node) {
    if (item.first.IsScalar()) out.push_back(item.first.Scalar());
  }
  return out;
}

double NodeView::asScheduledNumber(Check check) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  switch (document_->scheduleMode()) {
    case ScheduleMode::kRefuse:
      problem(fmt::format(
          "expected {}, found a table {{time, value}} over flight time: this command reads the "
          "model at one time; give the time (lvstab pogo --time T) or read the file with "
          "model::ScheduledVehicle",
          checkText(check)));
      return nan;
    case ScheduleMode::kCollect: {
      const std::size_t before = document_->diagnostics().count();
      const Scheduled s = readScheduled(*this, check);
      if (document_->diagnostics().count() != before) return nan;
      document_->recordSchedule(ScheduleRecord{path_, s.times()});
      return s.values().front();
    }
    case ScheduleMode::kAtTime: {
      const std::size_t before = document_->diagnostics().count();
      const Scheduled s = readScheduled(*this, check);
      if (document_->diagnostics().count() != before) return nan;
      if (!s.covers(document_->scheduleTime())) {
        const std::pair<double, double> range = s.timeRange();
        problem(fmt::format("flight time {} s is outside the table [{}, {}] s",
                            document_->scheduleTime(), range.first, range.second));
        return nan;
      }
      return s.at(document_->scheduleTime());
    }
  }
  return nan;
}

double NodeView::asNumber(Check check) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (absent_) return nan;  // absence was reported by child()
  // Tables over time in the structure, propulsion and pogo sections; the flight section reads
  // its tables itself where it allows them (flight::readScheduled), so a map is no number there.
  const bool flight_section = path_.rfind("flight", 0) == 0;
  if (node_->node.IsMap() && !flight_section) return asScheduledNumber(check);
  if (!node_->node.IsScalar()) {
    problem(std::string("expected ") + checkText(check) + ", found " + describeNode(node_->node));
    return nan;
  }
  if (isQuoted(node_->node)) {
    problem(std::string("expected ") + checkText(check) + ", found the quoted string " +
            describeNode(node_->node) + " (write numbers without quotes)");
    return nan;
  }
  double value = nan;
  try {
    value = node_->node.as<double>();
  } catch (const YAML::Exception&) {
    problem(std::string("expected ") + checkText(check) + ", found " + describeNode(node_->node));
    return nan;
  }
  if (!passes(value, check)) {
    problem(std::string("expected ") + checkText(check) + ", found " + describeNode(node_->node));
    return nan;
  }
  if (!checkFieldRange(*this, value, describeNode(node_->node))) return nan;
  return value;
}

long long NodeView::asInteger(long long min_value, long long max_value) const {
  if (absent_) return min_value;
  const std::string expected = fmt::format("an integer in [{}, {}]", min_value, max_value);
  if (!node_->node.IsScalar()) {
    problem("expected " + expected + ", found " + describeNode(node_->node));
    return min_value;
  }
  long long value = 0;
  try {
    if (isQuoted(node_->node)) throw YAML::Exception(YAML::Mark::null_mark(), "quoted");
    value = node_->node.as<long long>();
  } catch (const YAML::Exception&) {
    problem("expected " + expected + ", found " + describeNode(node_->node));
    return min_value;
  }
  if (value < min_value || value > max_value) {
    problem("expected " + expected + ", found " + describeNode(node_->node));
    return min_value;
  }
  if (!checkFieldRange(*this, static_cast<double>(value), describeNode(node_->node)))
    return min_value;
  return value;
}

std::string NodeView::asString() const {
  if (absent_) return {};
  if (!node_->node.IsScalar()) {
    problem("expected a string, found " + describeNode(node_->node));
    return {};
  }
  return node_->node.Scalar();
}

bool NodeView::asBool() const {
  if (absent_) return false;
  try {
    if (node_->node.IsScalar()) return node_->node.as<bool>();
  } catch (const YAML::Exception&) {
  }
  problem("expected true or false, found " + describeNode(node_->node));
  return false;
}

std::vector<double> NodeView::asNumberList(Check check) const {
  std::vector<double> values;
  for (const NodeView& element : elements()) values.push_back(element.asNumber(check));
  return values;
}

double NodeView::requiredNumber(std::string_view key, Check check) const {
  return child(key).asNumber(check);
}

std::optional<double> NodeView::optionalNumber(std::string_view key, Check check) const {
  if (!has(key)) return std::nullopt;
  return child(key).asNumber(check);
}

double NodeView::numberOr(std::string_view key, double default_value, Check check) const {
  return has(key) ? child(key).asNumber(check) : default_value;
}

long long NodeView::requiredInteger(std::string_view key, long long min_value,
                                    long long max_value) const {
  return child(key).asInteger(min_value, max_value);
}

long long NodeView::integerOr(std::string_view key, long long default_value, long long min_value,
                              long long max_value) const {
  return has(key) ? child(key).asInteger(min_value, max_value) : default_value;
}

std::string NodeView::requiredString(std::string_view key) const {
  const NodeView c = child(key);
  std::string value = c.asString();
  if (!c.isAbsent() && c.isScalar() && value.empty()) c.problem("expected a non-empty string");
  return value;
}

std::optional<std::string> NodeView::optionalString(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return child(key).asString();
}

std::string NodeView::stringOr(std::string_view key, std::string default_value) const {
  return has(key) ? child(key).asString() : std::move(default_value);
}

std::string NodeView::requiredChoice(std::string_view key,
                                     std::initializer_list<std::string_view> choices) const {
  return requiredChoice(key, std::vector<std::string>(choices.begin(), choices.end()));
}

std::string NodeView::requiredChoice(std::string_view key,
                                     const std::vector<std::string>& choices) const {
  const NodeView c = child(key);
  if (c.isAbsent()) return {};
  std::string value = c.asString();
  for (const std::string& choice : choices) {
    if (value == choice) return value;
  }
  c.problem("expected one of " + joinChoices(choices) + ", found " + c.describe());
  return {};
}

std::string NodeView::choiceOr(std::string_view key, std::string default_value,
                               std::initializer_list<std::string_view> choices) const {
  return has(key) ? requiredChoice(key, choices) : std::move(default_value);
}

std::string NodeView::choiceOr(std::string_view key, std::string default_value,
                               const std::vector<std::string>& choices) const {
  return has(key) ? requiredChoice(key, choices) : std::move(default_value);
}

bool NodeView::boolOr(std::string_view key, bool default_value) const {
  return has(key) ? child(key).asBool() : default_value;
}

std::vector<double> NodeView::requiredNumberList(std::string_view key, Check check) const {
  return child(key).asNumberList(check);
}

std::filesystem::path NodeView::requiredFilePath(std::string_view key) const {
  const NodeView c = child(key);
  const std::string text = c.asString();
  if (text.empty()) return {};
  std::filesystem::path p(text);
  if (p.is_relative()) p = document_->directory() / p;
  if (!std::filesystem::exists(p)) {
    c.problem("file '" + p.string() + "' does not exist");
  }
  return p;
}

// ----------------------------------------------------------------------------- Document

Document::Document(std::shared_ptr<const ParsedNode> root, std::string file_name)
    : root_(std::move(root)),
      file_name_(std::move(file_name)),
      diagnostics_(std::make_unique<Diagnostics>()),
      schedules_(std::make_unique<std::vector<ScheduleRecord>>()) {}

Document Document::atTime(double time_s) const {
  Document d(root_, file_name_);
  d.schedule_mode_ = ScheduleMode::kAtTime;
  d.schedule_time_s_ = time_s;
  return d;
}

Document Document::collectingSchedules() const {
  Document d(root_, file_name_);
  d.schedule_mode_ = ScheduleMode::kCollect;
  return d;
}

namespace {

[[noreturn]] void throwFileProblem(const std::string& name, int line, int column,
                                   const std::string& message) {
  throw ModelFileError({Problem{SourceLocation{name, line, column}, "", message}});
}

[[noreturn]] void throwParseError(const std::string& name, const YAML::Exception& e) {
  const int line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
  const int column = e.mark.column >= 0 ? e.mark.column + 1 : 0;
  if (dynamic_cast<const YAML::DeepRecursion*>(&e) != nullptr) {
    throwFileProblem(name, line, column,
                     fmt::format("nesting deeper than {} levels (a model file nests a few levels)",
                                 kMaxNestingDepth));
  }
  throwFileProblem(name, line, column, "not well-formed YAML/JSON: " + e.msg);
}

/// Refuses text that is not a text file (NUL or other control bytes) before yaml-cpp
/// reports it as a puzzling syntax error.
void checkTextBytes(const std::string& text, const std::string& name) {
  // UTF-16 and UTF-32 files (with a byte-order mark) hold NUL bytes; yaml-cpp reads them.
  const bool wide = text.size() >= 2 && ((text[0] == '\xFF' && text[1] == '\xFE') ||
                                         (text[0] == '\xFE' && text[1] == '\xFF') ||
                                         (text[0] == '\0' && text[1] == '\0'));
  if (wide) return;
  int line = 1;
  int column = 1;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte == '\n') {
      ++line;
      column = 1;
      continue;
    }
    if (byte < 0x20 && byte != '\t' && byte != '\r') {
      throwFileProblem(name, line, column,
                       fmt::format("control byte 0x{:02x} in the file (expected a YAML or JSON "
                                   "text file)",
                                   static_cast<unsigned>(byte)));
    }
    ++column;
  }
}

/// Walks the parsed tree without recursion and refuses nesting deeper than
/// kMaxNestingDepth, lists or maps longer than kMaxCollectionSize, and more than
/// kMaxTotalValues values in all (which also stops alias bombs, whose shared nodes would
/// be expanded by the readers).
void checkTreeLimits(const YAML::Node& root, const std::string& name) {
  std::vector<std::pair<YAML::Node, std::size_t>> stack{{root, 1}};
  std::size_t values = 0;
  while (!stack.empty()) {
    const auto [node, depth] = stack.back();
    stack.pop_back();
    const YAML::Mark mark = node.Mark();
    const int line = mark.line >= 0 ? mark.line + 1 : 0;
    const int column = mark.column >= 0 ? mark.column + 1 : 0;
    if (++values > kMaxTotalValues) {
      throwFileProblem(
          name, line, column,
          fmt::format("more than {} values in the file (aliases expanded)", kMaxTotalValues));
    }
    if (!node.IsSequence() && !node.IsMap()) continue;
    if (depth >= kMaxNestingDepth) {
      throwFileProblem(name, line, column,
                       fmt::format("nesting deeper than {} levels (a model file nests a few "
                                   "levels)",
                                   kMaxNestingDepth));
    }
    if (node.size() > kMaxCollectionSize) {
      throwFileProblem(name, line, column,
                       fmt::format("a {} of {} items (at most {} allowed in a model file)",
                                   node.IsMap() ? "map" : "list", node.size(), kMaxCollectionSize));
    }
    for (const auto& item : node) {
      if (node.IsMap()) {
        stack.emplace_back(item.second, depth + 1);
      } else {
        stack.emplace_back(item, depth + 1);
      }
    }
  }
}

}  // namespace

Document Document::fromString(const std::string& text, const std::string& name) {
  if (text.size() > kMaxFileBytes) {
    throwFileProblem(name, 0, 0,
                     fmt::format("the file has {} bytes, above the {} MiB a model file may have "
                                 "(large structures go in Matrix Market files)",
                                 text.size(), kMaxFileBytes >> 20U));
  }
  checkTextBytes(text, name);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throwParseError(name, e);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw ModelFileError({Problem{SourceLocation{name, 0, 0}, "", "the file is empty"}});
  }
  checkTreeLimits(root, name);
  return Document(wrap(root), name);
}

Document Document::loadFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    throw ModelFileError({Problem{SourceLocation{path.string(), 0, 0}, "", "no such file"}});
  }
  if (std::filesystem::is_regular_file(path, ec) &&
      std::filesystem::file_size(path, ec) > kMaxFileBytes) {
    throw ModelFileError(
        {Problem{SourceLocation{path.string(), 0, 0}, "",
                 fmt::format("the file has {} bytes, above the {} MiB a model file may have (large "
                             "structures go in Matrix Market files)",
                             std::filesystem::file_size(path, ec), kMaxFileBytes >> 20U)}});
  }
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) {
    throw ModelFileError(
        {Problem{SourceLocation{path.string(), 0, 0}, "", "cannot open the file for reading"}});
  }
  std::ostringstream text;
  text << in.rdbuf();
  return fromString(text.str(), path.string());
}

Document::Document(Document&&) noexcept = default;
Document& Document::operator=(Document&&) noexcept = default;
Document::~Document() = default;

NodeView Document::root() const { return NodeView(this, root_, ""); }

std::filesystem::path Document::directory() const {
  const std::filesystem::path parent = std::filesystem::path(file_name_).parent_path();
  return parent.empty() ? std::filesystem::path(".") : parent;
}

}  // namespace lvstab::io
