// lvstab pogo — the fast method of seed 000 (sections 3–4, eqs 13–28).
//
// 1. Fit H(s) = R(s)/s on the imaginary axis with common poles (vector fitting), the
//    error checked at the midpoints of the grid (the grid doubles while the check fails):
//      H(s) ~ sum_k c_k/(s - a_k) + D0,
//    so that R(s) = s M_pq + D_pq + sum_k chat_k/(s - a_k) (eq. 13/14) with
//      M_pq = D0,  D_pq = sum_k c_k,  chat_k = a_k c_k.
// 2. Factor each residue chat_k = U_k S_k V_k^* (SVD, numerical rank r_k, eq. 16–17).
// 3. Auxiliary variables (derived in docs/pogo.md; the printed eqs 19–25 have typos):
//    - conjugate pair a = alpha + j beta: y1 (r_k real DOFs) with
//        s^2 y1 - 2 alpha s y1 + |a|^2 y1 - s Vr^T x_q + (alpha Vr^T - beta Vi^T) x_q = 0,
//        force  s^2 (2/beta) Ui y1 + s (2 Ur - (2 alpha/beta) Ui) y1 - s (2/beta) Ui Vr^T x_q,
//      with U = Ur + j Ui := U_k S_k, V = Vr + j Vi;
//    - real pole a: w (r_k real DOFs) with  s^2 w - a s w - s V^T x_q = 0,  force s U w
//      (this adds r_k spurious roots at s = 0, removed by count).
// 4. Coupled second-order system M_c, C_c, K_c (eqs 24–26) and its eigenvalues (eqs 27–28)
//    from the first-order companion matrix after DOF and time scaling and Parlett–Reinsch
//    balancing, by a dense real QR eigensolver.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "lvstab/fit/rational_model.h"
#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

struct StateSpaceFit;  // state_space_fit.h
struct FastResult;

struct FastOptions {
  int fit_order = 0;             ///< 0: automatic (smallest order meeting fit_tolerance)
  int max_fit_order = 40;        ///< cap for the automatic order
  double fit_tolerance = 1e-8;   ///< worst per-entry relative RMS error of the fit of R/s
  double fit_fmin_hz = 0.0;      ///< <= 0: fmin / 2
  double fit_fmax_hz = 0.0;      ///< <= 0: 1.5 fmax
  int fit_samples = 64;          ///< first grid of R(j omega)/(j omega), linear in frequency
  int max_fit_samples = 1024;    ///< the grid doubles up to this while the midpoint check fails
  double rank_tolerance = 1e-9;  ///< singular values below this x sigma_1 are dropped
  /// Poles (rad/s) that start the automatic order search (e.g. the fitted poles of the
  /// previous time of a sweep, pogo/sweep.h), in the fit::RationalModel layout; empty: the
  /// search starts from its own poles. Ignored with fit_order > 0 or above max_fit_order.
  VectorXcd initial_poles;
  /// With initial_poles: try their residues alone before relocating them
  /// (fit::OrderSelectionOptions::given_poles_residues_first; set by the sweep).
  bool initial_poles_residues_first = false;
  /// R(s) of this problem's lumped network from its state space (state_space_fit.h): with
  /// fit_order 0 it replaces the fit (steps 2-4 unchanged). Set by pogo::analyze(vehicle) for
  /// a general lumped network; valid only for the network it was built from.
  std::shared_ptr<const StateSpaceFit> state_space;
  /// Not run: this result stands for the fast method (its fit, and its eigenvalues as the
  /// exact method's starts), marked FastResult::continued. Set by a sweep whose R(s) is the
  /// same at every time (SweepOptions::constant_impedance): the previous time's fit and roots.
  std::shared_ptr<const FastResult> continued;

  void validate() const;
};

/// R(s) in the eq. 13 form, with the residues as actually used (after rank truncation).
struct ImpedanceFit {
  MatrixXd M_pq;                    ///< lim R(s)/s (rows x cols of R)
  MatrixXd D_pq;                    ///< rows x cols
  VectorXcd poles;                  ///< rad/s; pairs consecutive, Im > 0 first
  std::vector<MatrixXcd> residues;  ///< chat_k (rows x cols), rank-truncated
  std::vector<int> ranks;           ///< r_k
  /// The poles and residues are R's own, not fitted: the eigenvalues of a lumped network's
  /// state matrix and their residues (state_space_fit.h, checked against R). The exact method
  /// takes them as the poles of R without refining them on R.
  bool exact_poles = false;
  [[nodiscard]] MatrixXcd evaluate(Complex s) const;
  /// dR/ds of the fit: M_pq - sum_k chat_k / (s - a_k)^2.
  [[nodiscard]] MatrixXcd derivative(Complex s) const;
};

/// The problem with R(s) replaced by the fit (and R' by the fit's analytic derivative): the
/// cheap model on which continuations walk (pogo/margins.h).
CoupledProblem fittedProblem(const CoupledProblem& problem, const ImpedanceFit& fit);
/// The problem itself (the exact R) whose Newton steps take R' from the fit
/// (CoupledProblem::withNewtonDerivative): one evaluation of R per Newton step.
CoupledProblem withFittedNewtonDerivative(const CoupledProblem& problem, const ImpedanceFit& fit);

enum class FastStatus { kOk, kFitNotConverged, kIllConditioned, kEigenFailed };
const char* toString(FastStatus status);

struct FastResult {
  FastStatus status = FastStatus::kOk;
  std::string message;
  ImpedanceFit fit;
  int fit_order = 0;
  double fit_error =
      0.0;  ///< worst entry relative RMS error of the fit of R/s (samples + midpoints)
  int fit_iterations = 0;
  int fit_total_iterations = 0;  ///< pole relocations of every fit tried (order search, refits)
  int fit_samples = 0;           ///< samples of the final fit (its midpoints checked too)
  int fit_refits = 0;            ///< grid doublings after a failed midpoint check
  /// R(s) was the network's state space (FastOptions::state_space), not a fit: fit_order is
  /// its number of poles, fit_error its largest difference from R(s) at fit_samples checks.
  bool from_state_space = false;
  /// Not computed for this problem (FastOptions::continued): the fit of an identical R from an
  /// earlier time of a sweep, and as eigenvalues that time's roots (starts, not eigenvalues of
  /// this problem's eq. 28); no fast-vs-exact comparison is made with them.
  bool continued = false;
  Eigen::Index augmented_dofs = 0;
  std::vector<Complex> eigenvalues;  ///< every eigenvalue of eq. 28, spurious zeros removed
  double fit_seconds = 0.0;
  double eigen_seconds = 0.0;

  [[nodiscard]] Status outcome() const;
  [[nodiscard]] std::string briefReport() const;
  /// The brief report, the fit's samples and refits, the timings.
  [[nodiscard]] std::string fullReport() const;
};

/// Steps 1–4 for the band.
FastResult solveFast(const CoupledProblem& problem, const Band& band, const FastOptions& options);

}  // namespace lvstab::pogo
