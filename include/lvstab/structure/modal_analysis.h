// lvstab — undamped normal modes of the free–free structure.
//
// Solves the generalized symmetric eigenproblem  K phi = omega^2 M phi  (M positive definite,
// K positive semi-definite, singular for a free–free vehicle) for the modes with frequency
// at or below a cut-off. Modes are mass-normalised: phi_k^T M phi_k = 1, so that
// Phi^T M Phi = I and Phi^T K Phi = diag(omega_k^2).
//
// Scaling. Both paths first scale the pencil with D = diag(M)^(-1/2):
//   Ms = D M D (unit diagonal),  Ks = D K D / s,  s = max_i K_ii / M_ii  (rad^2/s^2),
// so that SI matrices (masses 1e5 kg, stiffnesses 1e9 N/m) keep their digits.
// `stiffness_scale` in the result is s.
//
// Rigid-body modes. A mode is rigid when omega^2 <= rigid_tolerance * s (default 1e-10 of the
// stiffness/mass scale s, i.e. a frequency 1e-5 of the highest "element" frequency). Its
// omega is reported as exactly 0. A connected free–free chain has exactly one rigid mode.
//
// Methods.
//  * Dense: scaled Eigen::GeneralizedSelfAdjointEigenSolver, all n modes, then the cut-off.
//    O(n^3); the default for n <= dense_size_limit.
//  * Sparse: shift-invert Lanczos (Spectra::SymGEigsShiftSolver) on (Ks - sigma Ms)^-1 Ms with a
//    negative shift sigma = -0.1 lambda_cut (so the singular K of a free–free structure is no
//    problem; Ks - sigma Ms is positive definite and factorised once by sparse Cholesky). The
//    number of modes below the cut-off is counted first from the inertia of the LDL^T
//    factorisation of Ks - lambda_cut Ms (Sylvester's law: the Sturm count), so no mode below the
//    cut-off is missed; the result reports the count and flags a mismatch. No dense O(n^3) work.
//
// Example:
//   ModalOptions options;
//   options.cutoff_frequency_hz = 50.0;
//   ModalResult modes = computeModes(model, options);
//   if (!modes.ok()) std::cerr << modes.fullReport();
//   for (Eigen::Index k = 0; k < modes.size(); ++k) use(modes.frequency_hz(k),
//   modes.shapes.col(k));
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/core/status.h"

namespace lvstab::structure {

class StructuralModel;

enum class ModalMethod {
  kAuto,    ///< dense for n <= dense_size_limit, sparse otherwise
  kDense,   ///< dense generalized eigensolver (all modes)
  kSparse,  ///< shift-invert Lanczos; needs a finite cut-off or max_modes
};

struct ModalOptions {
  /// Keep the modes with frequency <= this (Hz). Infinity keeps all (dense only). > 0.
  double cutoff_frequency_hz = std::numeric_limits<double>::infinity();
  /// Keep at most this many modes (the lowest); 0 = no limit.
  std::size_t max_modes = 0;
  ModalMethod method = ModalMethod::kAuto;
  /// kAuto uses the dense path up to this many DOFs. >= 1.
  Eigen::Index dense_size_limit = 600;
  /// The dense path refuses models larger than this (O(n^3) work and n^2 memory). >= 1.
  Eigen::Index dense_hard_limit = 5000;
  /// omega^2 <= rigid_tolerance * stiffness_scale means rigid. In (0, 1e-3].
  double rigid_tolerance = 1e-10;
  /// Lanczos convergence tolerance (relative, Spectra's tol). In (0, 1e-3].
  double lanczos_tolerance = 1e-10;
  /// Lanczos restarts allowed. >= 1.
  int max_iterations = 1000;
  /// A mode whose scaled residual ||Ks v - lambda Ms v|| / ||Ms v|| exceeds this makes the status
  /// kInaccurate. In (0, 1).
  double residual_tolerance = 1e-6;

  /// Throws InputError naming the option, the expected range and the value found.
  void validate() const;
};

enum class ModalStatus {
  kConverged,     ///< every mode found, residuals below tolerance
  kNotConverged,  ///< Lanczos did not converge within max_iterations
  kInaccurate,    ///< a residual above tolerance, or the Sturm count disagrees with the modes found
  kFailed,        ///< a factorisation failed (matrix not definite as required)
};

const char* toString(ModalStatus status);
const char* toString(ModalMethod method);

/// The modes, by ascending frequency.
struct ModalResult {
  ModalStatus status = ModalStatus::kFailed;
  std::string message;  ///< what went wrong, empty when converged
  ModalMethod method_used = ModalMethod::kDense;

  VectorXd omega_squared;  ///< omega_k^2 (rad^2/s^2); exactly 0 for rigid modes
  VectorXd omega_rad_s;    ///< omega_k (rad/s)
  VectorXd frequency_hz;   ///< omega_k / 2 pi (Hz)
  MatrixXd shapes;         ///< n x m, mass-normalised: Phi^T M Phi = I
  /// Generalized mass of each mode normalised to unit maximum displacement (max_i |phi_i| = 1):
  /// 1 / max_i |phi_ik|^2 (kg). For the rigid translation of a chain it is the total mass.
  VectorXd generalized_mass_kg;
  std::vector<bool> rigid;  ///< rigid-body mode?

  double cutoff_frequency_hz = std::numeric_limits<double>::infinity();
  double stiffness_scale = 1.0;  ///< s = max K_ii / M_ii (rad^2/s^2)
  double max_residual = 0.0;     ///< largest scaled residual
  /// Sparse path: number of eigenvalues below the cut-off by the Sturm count (-1 unknown).
  long long sturm_count = -1;
  int iterations = 0;  ///< Lanczos restarts (0 for dense)

  [[nodiscard]] Eigen::Index size() const { return omega_squared.size(); }
  [[nodiscard]] std::size_t rigidCount() const;
  [[nodiscard]] std::size_t elasticCount() const {
    return static_cast<std::size_t>(size()) - rigidCount();
  }
  [[nodiscard]] bool ok() const { return status == ModalStatus::kConverged; }
  /// The shared status (lvstab/core/status.h): kInaccurate and kNotConverged are not usable.
  [[nodiscard]] Status outcome() const;
  /// One line: "12 modes <= 50 Hz (1 rigid, 11 elastic), sparse, converged".
  [[nodiscard]] std::string briefReport() const;
  /// Several lines: status, method, counts, scale, residual, message, frequency list.
  [[nodiscard]] std::string fullReport() const;
};

/// The modes of the model (see the file comment). Throws InputError for invalid options, or
/// when the dense path is needed (infinite cut-off and no max_modes) for a model larger than
/// dense_hard_limit. Numerical trouble is reported in the status.
ModalResult computeModes(const StructuralModel& model, const ModalOptions& options = {});

/// The same for a pencil given as matrices (M symmetric positive definite, K symmetric positive
/// semi-definite, same size).
ModalResult computeModes(const SparseMatrixd& M, const SparseMatrixd& K,
                         const ModalOptions& options = {});

/// Number of eigenvalues of K phi = lambda M phi with lambda < lambda_threshold (rad^2/s^2), from
/// the inertia of LDL^T(K - lambda_threshold M) (Sylvester). -1 when the factorisation fails.
long long countEigenvaluesBelow(const SparseMatrixd& M, const SparseMatrixd& K,
                                double lambda_threshold);

/// Number of rigid-body modes (eigenvalues below rigid_tolerance * max K_ii/M_ii), by the same
/// count; falls back to a dense solve for small n if the factorisation fails; -1 if unknown.
long long countRigidModes(const SparseMatrixd& M, const SparseMatrixd& K,
                          double rigid_tolerance = 1e-10);

}  // namespace lvstab::structure
