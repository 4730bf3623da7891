// lvstab — Python binding of `lvstab impedance`: lvstab.impedance(vehicle, fmin_hz, fmax_hz,
// points) gives R(j omega) on the command's grid, with .to_dict() equal to its --json
// (lvstab/report/impedance_json.h, the same writer).
#include <string>
#include <vector>

#include <fmt/format.h>
#include <pybind11/stl.h>

#include "binding_common.h"
#include "lvstab/core/error.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/report/impedance_json.h"

namespace lvstab::python {

namespace {

report::ImpedanceTable runImpedance(const model::Vehicle& vehicle, double fmin_hz, double fmax_hz,
                                    int points, bool log_spacing) {
  const report::ImpedanceGrid grid{fmin_hz, fmax_hz, points, log_spacing};
  grid.validate();
  if (!vehicle.propulsion) {
    throw InputError(
        fmt::format("{}: no 'propulsion' section: no impedance R(s)", sourceName(vehicle.source)));
  }
  py::gil_scoped_release release;
  return report::impedanceTable(*vehicle.propulsion, grid);
}

ComplexArray impedanceValues(const report::ImpedanceTable& t) {
  const py::ssize_t rows = static_cast<py::ssize_t>(t.row_names.size());
  const py::ssize_t cols = static_cast<py::ssize_t>(t.column_names.size());
  ComplexArray out({static_cast<py::ssize_t>(t.R.size()), rows, cols});
  Complex* p = out.mutable_data();
  for (const MatrixXcd& r : t.R) {
    for (Eigen::Index i = 0; i < rows; ++i) {
      for (Eigen::Index j = 0; j < cols; ++j) *p++ = r(i, j);
    }
  }
  return out;
}

}  // namespace

void bindImpedance(py::module_& m) {
  py::class_<report::ImpedanceTable>(m, "ImpedanceTable", R"doc(
The propulsion velocity impedance R(j omega) (seed eq. 8) on a frequency grid, as
`lvstab impedance` computes it.)doc")
      .def_property_readonly(
          "frequency_hz",
          [](const report::ImpedanceTable& t) { return realVector(t.frequency_hz); },
          "The grid (float64, Hz).")
      .def_property_readonly("R", &impedanceValues,
                             "complex128 of shape (K, rows, cols), N s/m: R at each frequency "
                             "(rows: the forces F1..F4; cols: the velocity of the tank node, "
                             "the pump node, then the other nodes the feed elements move with).")
      .def_property_readonly(
          "rows", [](const report::ImpedanceTable& t) { return t.row_names; },
          "The force rows F1..F4, each with its node.")
      .def_property_readonly(
          "columns", [](const report::ImpedanceTable& t) { return t.column_names; },
          "The velocity columns: tank node, pump node, other element nodes.")
      .def_property_readonly(
          "row_nodes", [](const report::ImpedanceTable& t) { return t.row_nodes; },
          "The structural node each force row acts on.")
      .def_property_readonly(
          "column_nodes", [](const report::ImpedanceTable& t) { return t.column_nodes; },
          "The structural node of each velocity column.")
      .def(
          "to_dict",
          [](const report::ImpedanceTable& t) { return toPython(report::impedanceJson(t)); },
          "What `lvstab impedance --json` writes (the same writer).")
      .def(
          "to_csv", [](const report::ImpedanceTable& t) { return report::impedanceCsv(t); },
          "What `lvstab impedance --csv` writes: |R| and phase (deg) of each entry.")
      .def("__len__",
           [](const report::ImpedanceTable& t) { return static_cast<py::ssize_t>(t.R.size()); });
  m.def("impedance", &runImpedance, py::arg("vehicle"), py::arg("fmin_hz"), py::arg("fmax_hz"),
        py::arg("points"), py::arg("log") = false, R"doc(
R(j omega) of the vehicle's feed system at `points` frequencies from fmin_hz to fmax_hz
(evenly, or logarithmically spaced with log=True), as `lvstab impedance --fmin --fmax
--points [--log]`. Returns an ImpedanceTable (.to_dict() equals the command's --json).
For R at arbitrary complex s use Vehicle.impedance(s). Raises InputError for a bad grid, a
vehicle without propulsion, or R not finite on the grid (an undamped propulsion mode).)doc");
}

}  // namespace lvstab::python
