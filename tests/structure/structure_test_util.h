// lvstab structure tests — building models from YAML text.
#pragma once

#include <string>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/structure/structure_reader.h"

namespace lvstab::structure::testutil {

/// x^T A y by a plain loop over the entries (keeps GCC's -Wnull-dereference quiet).
inline double bilinear(const SparseMatrixd& A, const VectorXd& x, const VectorXd& y) {
  double sum = 0.0;
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    for (SparseMatrixd::InnerIterator it(A, c); it; ++it)
      sum += x(it.row()) * it.value() * y(it.col());
  }
  return sum;
}

/// Reads `structure` from a YAML text (whole vehicle file); throws ModelFileError on problems.
inline StructuralModel modelFromYaml(const std::string& yaml) {
  const std::unique_ptr<io::Document> doc = model::openVehicleText(yaml, "test.yaml");
  std::optional<StructuralModel> s = readStructure(doc->root().child("structure"));
  doc->throwIfProblems();
  if (!s) throw InternalError("readStructure returned nothing without a problem");
  return std::move(*s);
}

/// The message of the ModelFileError thrown while reading, "" if none.
inline std::string readError(const std::string& yaml) {
  try {
    (void)modelFromYaml(yaml);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

/// YAML for a uniform free–free bar of `elements` elements (length L, EA, m').
inline std::string uniformBarYaml(double length_m, double ea_n, double mass_per_length,
                                  int elements, const std::string& mass_kind,
                                  const std::string& extra = "") {
  return fmt::format(
      "structure:\n"
      "  bars:\n"
      "    mass: {}\n"
      "    stations:\n"
      "      - {{id: aft, position: 0.0, mass_per_length: {:.17g}, EA: {:.17g}, elements: {}}}\n"
      "      - {{id: nose, position: {:.17g}}}\n{}",
      mass_kind, mass_per_length, ea_n, elements, length_m, extra);
}

/// YAML for a free–free chain of n equal masses m joined by n-1 equal springs k.
inline std::string chainYaml(int n, double mass_kg, double stiffness,
                             const std::string& extra = "") {
  std::string text = "structure:\n  nodes:\n";
  for (int i = 0; i < n; ++i) text += fmt::format("    - {{id: n{}, mass: {:.17g}}}\n", i, mass_kg);
  text += "  springs:\n";
  for (int i = 0; i + 1 < n; ++i) {
    text += fmt::format("    - {{between: [n{}, n{}], stiffness: {:.17g}}}\n", i, i + 1, stiffness);
  }
  return text + extra;
}

}  // namespace lvstab::structure::testutil
