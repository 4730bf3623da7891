#include "lvstab/report/json.h"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/io/atomic_file.h"

namespace lvstab::report {

nlohmann::json complexToJson(std::complex<double> z) {
  return nlohmann::json::array({z.real(), z.imag()});
}

namespace {
void checkFinite(const nlohmann::json& value, const std::string& path) {
  if (value.is_number_float()) {
    if (!std::isfinite(value.get<double>())) {
      throw InternalError("refusing to write a non-finite number at JSON path '" + path + "'");
    }
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it)
      checkFinite(it.value(), path + "/" + it.key());
  } else if (value.is_array()) {
    for (std::size_t i = 0; i < value.size(); ++i)
      checkFinite(value[i], path + "/" + std::to_string(i));
  }
}
}  // namespace

void requireFiniteNumbers(const nlohmann::json& value) { checkFinite(value, ""); }

namespace {
constexpr int kJsonIndent = 2;

std::string floatText(double value) {
  if (!std::isfinite(value)) return "null";  // as nlohmann's dump
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";  // keep it a float
  return text;
}

void appendJson(const nlohmann::json& value, int depth, std::string& out) {
  const std::string inner(static_cast<std::size_t>(kJsonIndent * (depth + 1)), ' ');
  const std::string outer(static_cast<std::size_t>(kJsonIndent * depth), ' ');
  if (value.is_object() || value.is_array()) {
    const bool object = value.is_object();
    if (value.empty()) {
      out += object ? "{}" : "[]";
      return;
    }
    out += object ? "{\n" : "[\n";
    bool first = true;
    for (auto it = value.begin(); it != value.end(); ++it) {
      out += first ? "" : ",\n";
      first = false;
      out += inner;
      if (object) out += nlohmann::json(it.key()).dump() + ": ";
      appendJson(it.value(), depth + 1, out);
    }
    out += "\n" + outer + (object ? "}" : "]");
  } else if (value.is_number_float()) {
    out += floatText(value.get<double>());
  } else {
    out += value.dump();
  }
}
}  // namespace

std::string jsonText(const nlohmann::json& value) {
  std::string out;
  appendJson(value, 0, out);
  return out;
}

void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& value) {
  requireFiniteNumbers(value);
  io::writeFileAtomically(path, jsonText(value) + "\n");
}

nlohmann::json statusJson(const Status& status) {
  return {{"code", toString(status.code())},
          {"detail", status.detail()},
          {"message", status.message()},
          {"usable", status.isUsable()}};
}

}  // namespace lvstab::report
