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

struct ReductionOptions {
  /// Keep the fixed-interface modes at or below this frequency (Hz); finite, > 0. A common
  /// choice is 1.5 to 2 times the highest frequency of interest.
  double cutoff_frequency_hz = std::numeric_limits<double>::quiet_NaN();
  /// How the fixed-interface modes are computed (its cut-off is overwritten by the one above).
  ModalOptions modal;
  /// Throws InputError naming the option, expected and found.
  void validate() const;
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

/// Craig–Bampton reduction (see the file comment). Throws InputError for invalid options or an
/// unknown or repeated DOF label, ModelInconsistencyError when K_ii is singular (a part of the
/// structure not connected to the boundary). The status of the eigen solve is in interior_modes.
ReducedStructure reduceCraigBampton(const StructuralModel& model,
                                    const std::vector<std::string>& kept_dofs,
                                    const ReductionOptions& options);

}  // namespace lvstab::structure
