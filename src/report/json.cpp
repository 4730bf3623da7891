#include "lvstab/report/json.h"

#include <cmath>
#include <string>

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

void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& value) {
  requireFiniteNumbers(value);
  io::writeFileAtomically(path, value.dump(2) + "\n");
}

nlohmann::json statusJson(const Status& status) {
  return {{"code", toString(status.code())},
          {"detail", status.detail()},
          {"message", status.message()},
          {"usable", status.isUsable()}};
}

}  // namespace lvstab::report
