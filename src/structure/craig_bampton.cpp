#include "lvstab/structure/craig_bampton.h"

#include <cmath>
#include <unordered_set>

#include <fmt/format.h>
#include <Eigen/SparseCholesky>

#include "lvstab/core/error.h"

namespace lvstab::structure {

namespace {

/// The sub-matrix A(rows, cols) of a sparse matrix; `row_map`/`col_map` give the new index of
/// each old index or -1.
SparseMatrixd extract(const SparseMatrixd& A, const std::vector<Eigen::Index>& row_map,
                      const std::vector<Eigen::Index>& col_map, Eigen::Index rows,
                      Eigen::Index cols) {
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index c = 0; c < A.outerSize(); ++c) {
    for (SparseMatrixd::InnerIterator it(A, c); it; ++it) {
      const Eigen::Index r = row_map[static_cast<std::size_t>(it.row())];
      const Eigen::Index cc = col_map[static_cast<std::size_t>(it.col())];
      if (r >= 0 && cc >= 0) triplets.emplace_back(r, cc, it.value());
    }
  }
  SparseMatrixd out(rows, cols);
  out.setFromTriplets(triplets.begin(), triplets.end());
  return out;
}

MatrixXd congruence(const SparseMatrixd& A, const MatrixXd& T) {
  const MatrixXd AT = A * T;
  MatrixXd R = T.transpose() * AT;
  const MatrixXd Rt = R.transpose();
  R = 0.5 * (R + Rt);
  return R;
}

}  // namespace

void ReductionOptions::validate() const {
  if (!(std::isfinite(cutoff_frequency_hz) && cutoff_frequency_hz > 0.0)) {
    throw InputError(fmt::format(
        "ReductionOptions.cutoff_frequency_hz: expected a finite positive frequency (Hz), found {}",
        cutoff_frequency_hz));
  }
  ModalOptions m = modal;
  m.cutoff_frequency_hz = cutoff_frequency_hz;
  m.validate();
}

std::string ReducedStructure::briefReport() const {
  return fmt::format("Craig-Bampton: {} boundary DOFs + {} fixed-interface modes = {} DOFs; {}",
                     boundary_dofs.size(), interior_modes.size(), model.size(),
                     interior_modes.briefReport());
}

ReducedStructure reduceCraigBampton(const StructuralModel& model,
                                    const std::vector<std::string>& kept_dofs,
                                    const ReductionOptions& options) {
  options.validate();
  const Eigen::Index n = model.size();
  std::vector<Eigen::Index> boundary;
  std::unordered_set<std::string> seen;
  for (const std::string& label : kept_dofs) {
    if (!seen.insert(label).second) {
      throw InputError("reduceCraigBampton: DOF '" + label + "' listed twice");
    }
    boundary.push_back(model.dofIndex(label));
  }
  const Eigen::Index b = static_cast<Eigen::Index>(boundary.size());
  std::vector<Eigen::Index> b_map(static_cast<std::size_t>(n), -1);
  std::vector<Eigen::Index> i_map(static_cast<std::size_t>(n), -1);
  for (Eigen::Index k = 0; k < b; ++k) b_map[static_cast<std::size_t>(boundary[k])] = k;
  std::vector<Eigen::Index> interior;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (b_map[static_cast<std::size_t>(k)] < 0) {
      i_map[static_cast<std::size_t>(k)] = static_cast<Eigen::Index>(interior.size());
      interior.push_back(k);
    }
  }
  const Eigen::Index ni = static_cast<Eigen::Index>(interior.size());
  if (ni == 0) {
    throw InputError("reduceCraigBampton: every DOF is kept; nothing to reduce");
  }

  const SparseMatrixd Kii = extract(model.K(), i_map, i_map, ni, ni);
  const SparseMatrixd Mii = extract(model.M(), i_map, i_map, ni, ni);
  const SparseMatrixd Kib = extract(model.K(), i_map, b_map, ni, b);

  // Fixed-interface modes (free modes, including rigid ones, when nothing is kept).
  ModalOptions modal = options.modal;
  modal.cutoff_frequency_hz = options.cutoff_frequency_hz;
  ModalResult interior_modes = computeModes(Mii, Kii, modal);

  // Constraint modes Psi = -Kii^-1 Kib: one factorisation, b solves.
  MatrixXd Psi(ni, b);
  if (b > 0) {
    Eigen::SimplicialLLT<SparseMatrixd, Eigen::Lower, Eigen::AMDOrdering<int>> llt(Kii);
    if (llt.info() != Eigen::Success) {
      throw ModelInconsistencyError(
          "reduceCraigBampton: the stiffness of the interior DOFs is singular: part of the "
          "structure is not connected to the kept DOFs");
    }
    const MatrixXd Kib_dense = MatrixXd(Kib);
    Psi = -llt.solve(Kib_dense);
  }

  const Eigen::Index m = interior_modes.size();
  MatrixXd T = MatrixXd::Zero(n, b + m);
  for (Eigen::Index k = 0; k < b; ++k) T(boundary[static_cast<std::size_t>(k)], k) = 1.0;
  for (Eigen::Index r = 0; r < ni; ++r) {
    const Eigen::Index row = interior[static_cast<std::size_t>(r)];
    if (b > 0) T.row(row).head(b) = Psi.row(r);
    if (m > 0) T.row(row).tail(m) = interior_modes.shapes.row(r);
  }

  const MatrixXd Mr = congruence(model.M(), T);
  const MatrixXd Kr = congruence(model.K(), T);
  std::vector<std::string> labels;
  for (Eigen::Index k = 0; k < b; ++k) labels.push_back(kept_dofs[static_cast<std::size_t>(k)]);
  for (Eigen::Index k = 0; k < m; ++k) labels.push_back(fmt::format("cb_mode_{}", k + 1));

  DampingDescription damping = model.damping();
  SparseMatrixd Cr;
  if (damping.kind == DampingKind::kMatrix) {
    Cr = congruence(model.C(), T).sparseView(0.0, 0.0);
  }
  StructuralModel reduced = StructuralModel::assemble(
      Mr.sparseView(0.0, 0.0), Kr.sparseView(0.0, 0.0), std::move(labels), std::move(damping), Cr);
  return ReducedStructure{std::move(reduced), std::move(T), std::move(boundary),
                          std::move(interior_modes)};
}

}  // namespace lvstab::structure
