// lvstab — modal truncation keeping named DOFs physical (Craig–Bampton reduction).
//
// The DOFs are split into boundary DOFs b (kept as physical coordinates, e.g. the tank-bottom,
// pump and thrust DOFs the POGO model couples to) and interior DOFs i. The reduced coordinates
// are q = [x_b; eta], with
//   x = T q,   T = [ I      0     ]   (rows b)
//                  [ Psi    Phi_i ]   (rows i)
//   Psi   = -K_ii^-1 K_ib           (static constraint modes, one per boundary DOF),
//   Phi_i = fixed-interface modes:  K_ii phi = omega^2 M_ii phi, omega <= cut-off,
//           mass-normalised,
// and M_r = T^T M T, K_r = T^T K T. A free–free structure stays free–free: the rigid mode is
// spanned by the constraint modes (Psi maps a uniform boundary motion to a uniform interior
// motion), so the reduced model has the same rigid-body modes. The reduced frequencies are
// upper bounds of the full ones (Rayleigh–Ritz) and converge as the cut-off grows.
//
// With no boundary DOF the reduction is plain modal truncation onto the free modes below the
// cut-off (including the rigid ones).
//
// Damping of the reduced model: Rayleigh stays Rayleigh (alpha M_r + beta K_r = T^T C T), an
// explicit matrix becomes T^T C T, and modal damping is re-assembled on the reduced model's own
// modes with the same ratio list (mode k of the reduced model gets the ratio of mode k).
//
// Example (POGO on a large structure):
//   ReductionOptions options;
//   options.cutoff_frequency_hz = 100.0;
//   ReducedStructure r = reduceCraigBampton(model, {"tank_bottom", "pump", "thrust"}, options);
//   const StructuralModel& small = r.model;   // labels: tank_bottom, pump, thrust, cb_mode_1, ...
//   VectorXd x_full = r.transformation * q;   // back to all physical DOFs
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/structure/modal_analysis.h"
#include "lvstab/structure/structural_model.h"

namespace lvstab::structure {

/// Memory the reduction may use for its dense arrays before it refuses (bytes): 2 GiB.
inline constexpr double kDefaultReductionMemoryLimitBytes = 2.0 * 1024.0 * 1024.0 * 1024.0;

struct ReductionOptions {
  /// Keep the fixed-interface modes at or below this frequency (Hz); finite, > 0. A common
  /// choice is 1.5 to 2 times the highest frequency of interest.
  double cutoff_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  /// Keep at least this many fixed-interface modes (the lowest), even above the cut-off.
  Eigen::Index min_interior_modes = 0;
  /// Refuse (InputError with the estimate) when the dense arrays of the reduction (see
  /// estimateCraigBampton) would need more than this. > 0.
  double max_memory_bytes = kDefaultReductionMemoryLimitBytes;
  /// How the fixed-interface modes are computed (its cut-off is overwritten by the one above).
  ModalOptions modal;
  /// Throws InputError naming the option, expected and found.
  void validate() const;
};

/// What a reduction will need, known before anything dense is allocated.
struct ReductionEstimate {
  Eigen::Index dofs = 0;            ///< DOFs of the full model
  Eigen::Index boundary_dofs = 0;   ///< kept DOFs
  Eigen::Index interior_modes = 0;  ///< fixed-interface modes the reduction will keep
  /// Bytes of the dense arrays: the transformation T and A T (n x (b + m) each), the
  /// constraint modes (n_i x b, twice), the mode shapes (n_i x m) and the Lanczos basis
  /// (n_i x max(2m + 1, m + 20)), 8 bytes a number.
  double bytes = 0.0;
};

struct ReducedStructure {
  /// Reduced model: the boundary DOFs first (their labels, in the order asked), then one
  /// coordinate per fixed-interface mode labelled "cb_mode_1", "cb_mode_2", ...
  StructuralModel model;
  /// x_full = transformation * q, n x (b + m).
  MatrixXd transformation;
  /// Indices in the full model of the boundary DOFs, in reduced order.
  std::vector<Eigen::Index> boundary_dofs;
  /// The fixed-interface modes (status, counts, reports).
  ModalResult interior_modes;

  [[nodiscard]] bool ok() const { return interior_modes.ok(); }
  [[nodiscard]] std::string briefReport() const;
};

/// The size of the reduction of `model` keeping `kept_dofs` with `options` (the number of
/// fixed-interface modes below the cut-off from the Sturm count of K_ii - omega_c^2 M_ii,
/// one sparse LDL^T; -1 modes and 0 bytes when that factorisation fails). Throws as
/// reduceCraigBampton for bad options and labels.
ReductionEstimate estimateCraigBampton(const StructuralModel& model,
                                       const std::vector<std::string>& kept_dofs,
                                       const ReductionOptions& options);

/// The reduction keeping only the lowest `interior_modes` fixed-interface modes of `reduced`
/// (at most those it has): the principal sub-matrices of its M, K (and C), the first columns
/// of its transformation. Equal to reducing with a cut-off between mode m and m + 1.
ReducedStructure keepInteriorModes(const ReducedStructure& reduced, Eigen::Index interior_modes);

/// Craig–Bampton reduction (see the file comment). Throws InputError for invalid options or an
/// unknown or repeated DOF label, or when estimateCraigBampton exceeds max_memory_bytes (the
/// message gives the estimate), ModelInconsistencyError when K_ii is singular (a part of the
/// structure not connected to the boundary). The status of the eigen solve is in interior_modes.
/// When K 1 = 0 (a free–free chain: uniform translation is a rigid mode) the constraint modes
/// are corrected so that T reproduces it exactly (Psi 1 = 1; the solve's rounding, amplified by
/// the condition number of K_ii, would otherwise give the reduced K a small nonzero eigenvalue
/// in place of the rigid mode: 7e-4 rad/s, "unstable", on a 580,000-DOF bar).
ReducedStructure reduceCraigBampton(const StructuralModel& model,
                                    const std::vector<std::string>& kept_dofs,
                                    const ReductionOptions& options);

}  // namespace lvstab::structure
