#include "lvstab/io/document.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace lvstab::io {

namespace detail {
struct YamlNode {
  YAML::Node node;
};
}  // namespace detail

namespace {

std::shared_ptr<const detail::YamlNode> wrap(const YAML::Node& node) {
  return std::make_shared<const detail::YamlNode>(detail::YamlNode{node});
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

std::string joinChoices(std::initializer_list<std::string_view> choices) {
  std::string text;
  for (std::string_view c : choices) {
    if (!text.empty()) text += ", ";
    text += "'" + std::string(c) + "'";
  }
  return text;
}

}  // namespace

// ----------------------------------------------------------------------------- NodeView

NodeView::NodeView(const Document* document, std::shared_ptr<const detail::YamlNode> node,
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
  std::vector<std::string> seen;
  for (const auto& item : node_->node) {
    const std::string key = item.first.IsScalar() ? item.first.Scalar() : std::string("?");
    const NodeView key_view(document_, wrap(item.first), childPath(key));
    if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
      key_view.problem("duplicate key '" + key + "'");
      ok = false;
      continue;
    }
    seen.push_back(key);
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string allowed;
      for (const auto& k : keys) allowed += (allowed.empty() ? "" : ", ") + k;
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
    out.emplace_back(document_, wrap(node_->node[i]), path_ + "[" + std::to_string(i) + "]");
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

double NodeView::asNumber(Check check) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (absent_) return nan;  // absence was reported by child()
  if (!node_->node.IsScalar()) {
    problem(std::string("expected ") + checkText(check) + ", found " + describeNode(node_->node));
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
    value = node_->node.as<long long>();
  } catch (const YAML::Exception&) {
    problem("expected " + expected + ", found " + describeNode(node_->node));
    return min_value;
  }
  if (value < min_value || value > max_value) {
    problem("expected " + expected + ", found " + describeNode(node_->node));
    return min_value;
  }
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
  const NodeView c = child(key);
  if (c.isAbsent()) return {};
  std::string value = c.asString();
  for (std::string_view choice : choices) {
    if (value == choice) return value;
  }
  c.problem("expected one of " + joinChoices(choices) + ", found " + c.describe());
  return {};
}

std::string NodeView::choiceOr(std::string_view key, std::string default_value,
                               std::initializer_list<std::string_view> choices) const {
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

Document::Document(std::shared_ptr<const detail::YamlNode> root, std::string file_name)
    : root_(std::move(root)),
      file_name_(std::move(file_name)),
      diagnostics_(std::make_unique<Diagnostics>()) {}

namespace {
[[noreturn]] void throwParseError(const std::string& name, const YAML::Exception& e) {
  Problem p;
  p.location = SourceLocation{name, e.mark.line >= 0 ? e.mark.line + 1 : 0,
                              e.mark.column >= 0 ? e.mark.column + 1 : 0};
  p.message = "not well-formed YAML/JSON: " + e.msg;
  throw ModelFileError({p});
}
}  // namespace

Document Document::fromString(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throwParseError(name, e);
  }
  if (!root.IsDefined() || root.IsNull()) {
    throw ModelFileError({Problem{SourceLocation{name, 0, 0}, "", "the file is empty"}});
  }
  return Document(wrap(root), name);
}

Document Document::loadFile(const std::filesystem::path& path) {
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
