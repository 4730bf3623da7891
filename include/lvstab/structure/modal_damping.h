// lvstab — modal damping (DESIGN.md 1.1).
//
// Modal damping with ratios zeta_k gives, for mass-normalised modes Phi (Phi^T M Phi = I),
//   C = M Phi diag(2 zeta_k omega_k) Phi^T M,
// so that Phi^T C Phi = diag(2 zeta_k omega_k): each mode is damped with its own ratio.
// Rigid-body modes get no damping (their omega is 0 anyway). Only the elastic modes present in
// `modes` contribute: with all n modes this is the exact modal damping matrix; with the modes
// below a cut-off it is the low-rank part that matters below the cut-off.
//
// The low-rank form C = B diag(c) B^T (B = M Phi_elastic, n x m) lets a large model use modal
// damping without an n x n matrix: apply() costs O(n m).
#pragma once

#include "lvstab/core/eigen_types.h"
#include "lvstab/structure/modal_analysis.h"
#include "lvstab/structure/structural_model.h"

namespace lvstab::structure {

/// C = B diag(c) B^T with B = M Phi_e (elastic modes only) and c_k = 2 zeta_k omega_k.
struct ModalDampingFactor {
  MatrixXd mass_times_shapes;  ///< B = M Phi_e, n x m (kg)
  VectorXd coefficients;       ///< c_k = 2 zeta_k omega_k (rad/s)
  VectorXd ratios;             ///< zeta_k of each elastic mode kept

  /// The n x n damping matrix B diag(c) B^T (N s/m).
  [[nodiscard]] MatrixXd dense() const;
  /// C v without forming C.
  [[nodiscard]] VectorXd apply(const Eigen::Ref<const VectorXd>& v) const;
};

/// The modal damping factor for the elastic modes in `modes` (mass-normalised shapes of the
/// pencil with mass matrix M), with the ratios of `damping` (kind kModal; the k-th elastic mode
/// gets damping.ratioOfElasticMode(k)). Throws InputError when damping is not modal, or when M
/// and the shapes differ in size.
ModalDampingFactor modalDampingFactor(const SparseMatrixd& M, const ModalResult& modes,
                                      const DampingDescription& damping);

}  // namespace lvstab::structure
