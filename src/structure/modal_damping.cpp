#include "lvstab/structure/modal_damping.h"

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::structure {

MatrixXd ModalDampingFactor::dense() const {
  const MatrixXd scaled = mass_times_shapes * coefficients.asDiagonal();
  MatrixXd C = scaled * mass_times_shapes.transpose();
  // Exactly symmetric (the product is symmetric up to rounding).
  const MatrixXd Ct = C.transpose();
  C = 0.5 * (C + Ct);
  return C;
}

VectorXd ModalDampingFactor::apply(const Eigen::Ref<const VectorXd>& v) const {
  const VectorXd modal = coefficients.cwiseProduct(mass_times_shapes.transpose() * v);
  return mass_times_shapes * modal;
}

// DESIGN.md 1.1: C = M Phi diag(2 zeta_k omega_k) Phi^T M, rigid modes excluded.
ModalDampingFactor modalDampingFactor(const SparseMatrixd& M, const ModalResult& modes,
                                      const DampingDescription& damping) {
  if (damping.kind != DampingKind::kModal) {
    throw InputError("modalDampingFactor: the damping is " + damping.describe() + ", not modal");
  }
  if (modes.shapes.rows() != M.rows()) {
    throw InputError(fmt::format("modalDampingFactor: mode shapes have {} rows, M has {}",
                                 modes.shapes.rows(), M.rows()));
  }
  const Eigen::Index m = static_cast<Eigen::Index>(modes.elasticCount());
  ModalDampingFactor f;
  f.mass_times_shapes.resize(M.rows(), m);
  f.coefficients.resize(m);
  f.ratios.resize(m);
  Eigen::Index j = 0;
  for (Eigen::Index k = 0; k < modes.size(); ++k) {
    if (modes.rigid[static_cast<std::size_t>(k)]) continue;
    const double zeta = damping.ratioOfElasticMode(static_cast<std::size_t>(j));
    f.ratios(j) = zeta;
    f.coefficients(j) = 2.0 * zeta * modes.omega_rad_s(k);
    f.mass_times_shapes.col(j) = M * modes.shapes.col(k);
    ++j;
  }
  return f;
}

}  // namespace lvstab::structure
