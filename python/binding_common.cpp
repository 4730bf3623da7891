// lvstab — Python bindings: the shared conversions (python/binding_common.h).
#include "binding_common.h"

#include <algorithm>

#include "lvstab/core/error.h"

namespace lvstab::python {

py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const nlohmann::json& e : j) list.append(toPython(e));
      return list;
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (auto it = j.begin(); it != j.end(); ++it) dict[py::str(it.key())] = toPython(*it);
      return dict;
    }
    default:
      throw InternalError("toPython: a JSON value of unexpected type");
  }
}

ComplexArray complexVector(const std::vector<Complex>& values) {
  ComplexArray out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

RealArray realVector(const std::vector<double>& values) {
  RealArray out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

IntArray intVector(const std::vector<long long>& values) {
  IntArray out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

BoolArray boolVector(const std::vector<bool>& values) {
  BoolArray out(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::object optionalFloat(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::none();
}

std::string sourceName(const std::string& source) { return source.empty() ? "vehicle" : source; }

}  // namespace lvstab::python
