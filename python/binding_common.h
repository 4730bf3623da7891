// lvstab — Python bindings: what the binding files share (conversions to Python and NumPy).
// Each binding file registers its classes and functions with one bindX(module) call from
// lvstab_module.cpp.
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

#include "lvstab/core/eigen_types.h"

namespace lvstab::python {

namespace py = pybind11;

using ComplexArray = py::array_t<Complex, py::array::c_style | py::array::forcecast>;
using RealArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<long long, py::array::c_style | py::array::forcecast>;
using BoolArray = py::array_t<bool, py::array::c_style | py::array::forcecast>;

/// A JSON document as Python dicts, lists, floats, ints, strs, bools and None.
py::object toPython(const nlohmann::json& j);

/// 1-D NumPy arrays (complex128, float64, int64, bool) of the values.
ComplexArray complexVector(const std::vector<Complex>& values);
RealArray realVector(const std::vector<double>& values);
IntArray intVector(const std::vector<long long>& values);
BoolArray boolVector(const std::vector<bool>& values);

/// A float, or None.
py::object optionalFloat(const std::optional<double>& v);

/// "vehicle" for a vehicle built in code, else its file (named in messages).
std::string sourceName(const std::string& source);

/// Registration of the binding files (one call each from the module).
void bindSweep(py::module_& m);
void bindImpedance(py::module_& m);
void bindDispersion(py::module_& m);
void bindFlightSweep(py::module_& m);

}  // namespace lvstab::python
