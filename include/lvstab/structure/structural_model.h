// lvstab — the longitudinal structural model of a launch vehicle (DESIGN.md 1.1).
//
// An immutable description of the structure in the seed's equation of motion
// (seed 000, eq. 9):  M xddot + C xdot + K x = F,  x the axial (longitudinal) displacement of
// each DOF along the vehicle axis, positive forward, SI units (kg, N s/m, N/m).
//
// One DOF per structural point; each DOF has a label (a node id, or the DOF label given with
// Matrix Market matrices). Later sections (propulsion, pogo) refer to structural points by
// these labels.
//
// Damping is kept as its description (DampingDescription) and as an assembled matrix C:
//  * none:     C = 0;
//  * rayleigh: C = alpha M + beta K;
//  * matrix:   C given explicitly (e.g. read from a Matrix Market file);
//  * modal:    C = M Phi diag(2 zeta_k omega_k) Phi^T M over the elastic modes, mass-normalised
//              Phi (rigid-body modes get no damping). This C is full (n x n); it is assembled only
//              for models of at most kModalDampingAssemblyLimit DOFs. For larger models reduce the
//              model first (reduceCraigBampton, whose result assembles its own modal damping) or
//              use the low-rank form of modal_damping.h. C() on a large modal model throws
//              InputError.
//
// Example:
//   StructuralModel model = StructuralModel::assemble(M, K, {"payload", "stage2"},
//                                                     DampingDescription::modal({0.02}));
//   Eigen::Index tank = model.dofIndex("stage2");
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "lvstab/core/eigen_types.h"

namespace lvstab::structure {

enum class DampingKind {
  kNone,      ///< C = 0
  kModal,     ///< modal damping ratios
  kRayleigh,  ///< C = alpha M + beta K
  kMatrix,    ///< an explicit damping matrix
};

/// How the structure is damped.
struct DampingDescription {
  DampingKind kind = DampingKind::kNone;
  /// kModal: one ratio for every elastic mode, or one per elastic mode by ascending frequency
  /// (at least as many as the model has elastic modes). Each in [0, 1).
  std::vector<double> modal_ratios;
  double rayleigh_alpha_per_s = 0.0;  ///< kRayleigh: alpha (1/s), >= 0
  double rayleigh_beta_s = 0.0;       ///< kRayleigh: beta (s), >= 0

  static DampingDescription none() { return {}; }
  static DampingDescription modal(std::vector<double> ratios);
  static DampingDescription rayleigh(double alpha_per_s, double beta_s);
  static DampingDescription matrix();

  /// kModal: the damping ratio of the elastic mode number `k` (0 = lowest elastic mode).
  /// Throws InputError when the list has neither one entry nor more than `k` entries.
  [[nodiscard]] double ratioOfElasticMode(std::size_t k) const;
  /// "none", "modal 0.02", "modal (12 ratios)", "rayleigh alpha=.., beta=..", "matrix".
  [[nodiscard]] std::string describe() const;
};

/// Models with at most this many DOFs get their modal damping matrix assembled.
inline constexpr Eigen::Index kModalDampingAssemblyLimit = 1000;

/// The longitudinal structural model. Immutable once built; cheap to query.
class StructuralModel {
 public:
  /// Builds the model and its damping matrix (see the file comment).
  /// `explicit_C` is used (and required, same size) when damping.kind == kMatrix, and must be
  /// empty otherwise. Throws InputError when sizes differ, labels are empty or repeated, a
  /// matrix is not square, or a modal ratio list is shorter than the number of elastic modes.
  /// The matrices are not checked for definiteness here (readStructure does that with field
  /// paths); M must be symmetric positive definite and K symmetric positive semi-definite.
  static StructuralModel assemble(SparseMatrixd M, SparseMatrixd K,
                                  std::vector<std::string> dof_labels, DampingDescription damping,
                                  SparseMatrixd explicit_C = {});

  /// Number of DOFs n.
  [[nodiscard]] Eigen::Index size() const { return M_.rows(); }
  /// Mass matrix (kg), n x n, symmetric positive definite.
  [[nodiscard]] const SparseMatrixd& M() const { return M_; }
  /// Stiffness matrix (N/m), n x n, symmetric positive semi-definite (singular when free-free).
  [[nodiscard]] const SparseMatrixd& K() const { return K_; }
  /// Damping matrix (N s/m), n x n. Throws InputError when the model has modal damping and more
  /// than kModalDampingAssemblyLimit DOFs (see hasAssembledDamping()).
  [[nodiscard]] const SparseMatrixd& C() const;
  /// False only for modal damping of a model larger than kModalDampingAssemblyLimit.
  [[nodiscard]] bool hasAssembledDamping() const { return damping_assembled_; }
  [[nodiscard]] const DampingDescription& damping() const { return damping_; }

  /// One label per DOF, in DOF order.
  [[nodiscard]] const std::vector<std::string>& dofLabels() const { return labels_; }
  /// The index of the DOF with this label, or nullopt.
  [[nodiscard]] std::optional<Eigen::Index> findDof(std::string_view label) const;
  /// The index of the DOF with this label; throws InputError "unknown structural DOF '<label>'
  /// (known: ...)" otherwise.
  [[nodiscard]] Eigen::Index dofIndex(std::string_view label) const;

  /// 1^T M 1 (kg): the mass of the structure moving rigidly when every DOF is a physical axial
  /// displacement (not meaningful for a reduced model with modal coordinates).
  [[nodiscard]] double rigidBodyMass() const;

 private:
  StructuralModel() = default;
  SparseMatrixd M_;
  SparseMatrixd K_;
  SparseMatrixd C_;
  std::vector<std::string> labels_;
  std::unordered_map<std::string, Eigen::Index> index_of_label_;
  DampingDescription damping_;
  bool damping_assembled_ = true;
};

}  // namespace lvstab::structure
