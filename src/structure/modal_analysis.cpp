#include "lvstab/structure/modal_analysis.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <Spectra/MatOp/SparseSymMatProd.h>
#include <Spectra/SymGEigsShiftSolver.h>
#include <fmt/format.h>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "lvstab/structure/structural_model.h"

namespace lvstab::structure {

namespace {

/// The pencil scaled by D = diag(M)^-1/2 and the stiffness/mass scale s (see the header).
struct ScaledPencil {
  SparseMatrixd Ms;
  SparseMatrixd Ks;
  VectorXd d;        // D
  double scale = 1;  // s (rad^2/s^2)
};

/// factor * D A D, entry by entry: O(nnz) (Eigen's diagonal x sparse x diagonal product
/// re-inserts every entry, quadratic in n for a 580,000-DOF chain).
SparseMatrixd scaledSymmetric(const SparseMatrixd& A, const VectorXd& d, double factor) {
  SparseMatrixd out = A;
  out.makeCompressed();
  for (Eigen::Index c = 0; c < out.outerSize(); ++c) {
    for (SparseMatrixd::InnerIterator it(out, c); it; ++it) {
      it.valueRef() *= factor * d(it.row()) * d(it.col());
    }
  }
  return out;
}

ScaledPencil scalePencil(const SparseMatrixd& M, const SparseMatrixd& K) {
  const Eigen::Index n = M.rows();
  if (M.cols() != n || K.rows() != n || K.cols() != n) {
    throw InputError(
        fmt::format("computeModes: M is {} x {} and K is {} x {}; expected square "
                    "matrices of one size",
                    M.rows(), M.cols(), K.rows(), K.cols()));
  }
  ScaledPencil p;
  p.d.resize(n);
  const VectorXd m_diag = M.diagonal();
  const VectorXd k_diag = K.diagonal();
  double scale = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(m_diag(i) > 0.0) || !std::isfinite(m_diag(i))) {
      throw InputError(fmt::format(
          "computeModes: mass matrix diagonal entry {} is {}; a positive definite mass matrix has "
          "a positive diagonal",
          i + 1, m_diag(i)));
    }
    p.d(i) = 1.0 / std::sqrt(m_diag(i));
    scale = std::max(scale, k_diag(i) * p.d(i) * p.d(i));
  }
  p.scale = scale > 0.0 ? scale : 1.0;
  p.Ms = scaledSymmetric(M, p.d, 1.0);
  p.Ks = scaledSymmetric(K, p.d, 1.0 / p.scale);
  return p;
}

long long negativePivots(const SparseMatrixd& A) {
  Eigen::SimplicialLDLT<SparseMatrixd, Eigen::Lower, Eigen::AMDOrdering<int>> ldlt(A);
  if (ldlt.info() != Eigen::Success) return -1;
  const VectorXd D = ldlt.vectorD();
  if (!D.allFinite()) return -1;
  return static_cast<long long>((D.array() < 0.0).count());
}

/// Shift-invert operator y = (Ks - sigma Ms)^-1 x by sparse Cholesky (sigma < 0 keeps the matrix
/// positive definite even when K is singular). Factorised once per shift.
class ShiftInvertCholesky {
 public:
  using Scalar = double;
  ShiftInvertCholesky(const SparseMatrixd& K, const SparseMatrixd& M) : K_(K), M_(M) {}
  [[nodiscard]] Eigen::Index rows() const { return K_.rows(); }
  [[nodiscard]] Eigen::Index cols() const { return K_.cols(); }
  void set_shift(double sigma) {  // NOLINT(readability-identifier-naming): Spectra's interface
    const SparseMatrixd A = K_ - sigma * M_;
    llt_.compute(A);
    ok_ = llt_.info() == Eigen::Success;
  }
  void perform_op(const double* x_in, double* y_out) const {  // NOLINT: Spectra's interface
    const Eigen::Map<const VectorXd> x(x_in, rows());
    Eigen::Map<VectorXd> y(y_out, rows());
    y.noalias() = llt_.solve(x);
  }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  const SparseMatrixd& K_;
  const SparseMatrixd& M_;
  Eigen::SimplicialLLT<SparseMatrixd, Eigen::Lower, Eigen::AMDOrdering<int>> llt_;
  bool ok_ = false;
};

/// Eigenpairs of the scaled pencil (ascending), before the cut-off.
struct RawModes {
  VectorXd lambda;  // scaled eigenvalues
  MatrixXd V;       // scaled-space vectors
};

/// Builds the result from scaled eigenpairs: cut-off, rigid flags, shapes, residuals.
void finish(const ScaledPencil& p, const RawModes& raw, double lambda_cut, const ModalOptions& o,
            ModalResult& r) {
  std::vector<Eigen::Index> order(static_cast<std::size_t>(raw.lambda.size()));
  std::iota(order.begin(), order.end(), Eigen::Index{0});
  std::sort(order.begin(), order.end(),
            [&](Eigen::Index a, Eigen::Index b) { return raw.lambda(a) < raw.lambda(b); });
  std::vector<Eigen::Index> kept;
  for (Eigen::Index k : order) {
    if (raw.lambda(k) > lambda_cut) break;
    if (o.max_modes > 0 && kept.size() >= o.max_modes) break;
    kept.push_back(k);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(kept.size());
  const Eigen::Index n = p.Ms.rows();
  r.omega_squared.resize(m);
  r.omega_rad_s.resize(m);
  r.frequency_hz.resize(m);
  r.generalized_mass_kg.resize(m);
  r.shapes.resize(n, m);
  r.rigid.assign(static_cast<std::size_t>(m), false);
  r.max_residual = 0.0;
  bool negative = false;
  for (Eigen::Index j = 0; j < m; ++j) {
    const Eigen::Index k = kept[static_cast<std::size_t>(j)];
    const double lambda = raw.lambda(k);
    VectorXd v = raw.V.col(k);
    VectorXd Msv(n);
    Msv.noalias() = p.Ms * v;
    const double mass_norm = std::sqrt(std::max(v.dot(Msv), 0.0));
    if (!(mass_norm > 0.0)) continue;  // cannot happen for a positive definite M
    v /= mass_norm;
    Msv /= mass_norm;
    // Residual in the scaled pencil: relative to the stiffness/mass scale s.
    VectorXd residual(n);
    residual.noalias() = p.Ks * v;
    residual -= lambda * Msv;
    r.max_residual = std::max(r.max_residual, residual.norm() / Msv.norm());
    const bool rigid = std::abs(lambda) <= o.rigid_tolerance;
    if (lambda < -o.rigid_tolerance) negative = true;
    r.rigid[static_cast<std::size_t>(j)] = rigid;
    r.omega_squared(j) = rigid ? 0.0 : lambda * p.scale;
    r.omega_rad_s(j) = std::sqrt(std::max(r.omega_squared(j), 0.0));
    r.frequency_hz(j) = hzFromRadPerSecond(r.omega_rad_s(j));
    VectorXd phi = p.d.cwiseProduct(v);  // mass-normalised: phi^T M phi = v^T Ms v = 1
    Eigen::Index imax = 0;
    phi.cwiseAbs().maxCoeff(&imax);
    if (phi(imax) < 0.0) phi = -phi;
    r.generalized_mass_kg(j) = 1.0 / (phi(imax) * phi(imax));
    r.shapes.col(j) = phi;
  }
  r.status = ModalStatus::kConverged;
  if (negative) {
    r.status = ModalStatus::kInaccurate;
    r.message = "negative eigenvalue below -rigid_tolerance: K is not positive semi-definite";
  } else if (r.max_residual > o.residual_tolerance) {
    r.status = ModalStatus::kInaccurate;
    r.message = fmt::format("largest scaled residual {:.3g} exceeds residual_tolerance {:.3g}",
                            r.max_residual, o.residual_tolerance);
  }
}

void solveDense(const ScaledPencil& p, double lambda_cut, const ModalOptions& o, ModalResult& r) {
  r.method_used = ModalMethod::kDense;
  const MatrixXd Kd = MatrixXd(p.Ks);
  const MatrixXd Md = MatrixXd(p.Ms);
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> solver(
      Kd, Md, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  if (solver.info() != Eigen::Success) {
    r.status = ModalStatus::kFailed;
    r.message = "dense generalized eigensolver failed (mass matrix not positive definite?)";
    return;
  }
  RawModes raw{solver.eigenvalues(), solver.eigenvectors()};
  finish(p, raw, lambda_cut, o, r);
}

void solveSparse(const ScaledPencil& p, double lambda_cut, const ModalOptions& o, ModalResult& r) {
  r.method_used = ModalMethod::kSparse;
  const Eigen::Index n = p.Ms.rows();
  const bool finite_cut = std::isfinite(lambda_cut);
  if (finite_cut) r.sturm_count = negativePivots(p.Ks - lambda_cut * p.Ms);
  Eigen::Index nev = r.sturm_count >= 0
                         ? static_cast<Eigen::Index>(r.sturm_count)
                         : std::max<Eigen::Index>(8, static_cast<Eigen::Index>(o.max_modes));
  if (o.max_modes > 0) nev = std::min(nev, static_cast<Eigen::Index>(o.max_modes));
  if (nev == 0) {
    finish(p, RawModes{VectorXd(0), MatrixXd(n, 0)}, lambda_cut, o, r);
    return;
  }
  const double shift_floor = 10.0 * o.rigid_tolerance;
  const double sigma = -std::max(shift_floor, finite_cut ? 0.1 * lambda_cut : 100.0 * shift_floor);
  ShiftInvertCholesky op(p.Ks, p.Ms);
  Spectra::SparseSymMatProd<double> bop(p.Ms);
  while (true) {
    if (nev + 1 >= n || (nev > n / 3 && n <= o.dense_hard_limit)) {
      // Lanczos needs nev < ncv <= n and is no better than dense for a large share of the modes.
      solveDense(p, lambda_cut, o, r);  // method_used says so
      return;
    }
    const Eigen::Index ncv = std::min(n, std::max(2 * nev + 1, nev + 20));
    Spectra::SymGEigsShiftSolver<ShiftInvertCholesky, Spectra::SparseSymMatProd<double>,
                                 Spectra::GEigsMode::ShiftInvert>
        solver(op, bop, nev, ncv, sigma);
    if (!op.ok()) {
      r.status = ModalStatus::kFailed;
      r.message =
          "Cholesky factorisation of K - sigma M failed (M not positive definite or K "
          "not positive semi-definite)";
      return;
    }
    solver.init();
    solver.compute(Spectra::SortRule::LargestAlge, o.max_iterations, o.lanczos_tolerance,
                   Spectra::SortRule::SmallestAlge);
    r.iterations += static_cast<int>(solver.num_iterations());
    if (solver.info() != Spectra::CompInfo::Successful) {
      RawModes raw{solver.eigenvalues(), solver.eigenvectors()};
      finish(p, raw, lambda_cut, o, r);
      r.status = ModalStatus::kNotConverged;
      r.message = fmt::format("Lanczos did not converge within {} iterations ({} modes asked)",
                              o.max_iterations, nev);
      return;
    }
    RawModes raw{solver.eigenvalues(), solver.eigenvectors()};
    const bool all_below = (raw.lambda.array() <= lambda_cut).all();
    const bool capped = o.max_modes > 0 && static_cast<std::size_t>(nev) >= o.max_modes;
    if (r.sturm_count < 0 && all_below && !capped) {
      nev *= 2;  // no count: ask for more until one mode is above the cut-off
      continue;
    }
    finish(p, raw, lambda_cut, o, r);
    if (r.sturm_count >= 0 && o.max_modes == 0 && r.status == ModalStatus::kConverged) {
      const long long found = static_cast<long long>(r.size());
      if (found != r.sturm_count) {
        r.status = ModalStatus::kInaccurate;
        r.message =
            fmt::format("the Sturm count gives {} modes below the cut-off, Lanczos found {}",
                        r.sturm_count, found);
      }
    }
    return;
  }
}

}  // namespace

const char* toString(ModalStatus status) {
  switch (status) {
    case ModalStatus::kConverged:
      return "converged";
    case ModalStatus::kNotConverged:
      return "not converged";
    case ModalStatus::kInaccurate:
      return "inaccurate";
    case ModalStatus::kFailed:
      return "failed";
  }
  return "?";
}

const char* toString(ModalMethod method) {
  switch (method) {
    case ModalMethod::kAuto:
      return "auto";
    case ModalMethod::kDense:
      return "dense";
    case ModalMethod::kSparse:
      return "sparse";
  }
  return "?";
}

void ModalOptions::validate() const {
  auto fail = [](const std::string& name, const std::string& expected, double found) {
    throw InputError(fmt::format("ModalOptions.{}: expected {}, found {}", name, expected, found));
  };
  if (!(cutoff_frequency_hz > 0.0)) {
    fail("cutoff_frequency_hz", "a positive frequency (Hz) or infinity", cutoff_frequency_hz);
  }
  if (dense_size_limit < 1) {
    fail("dense_size_limit", ">= 1", static_cast<double>(dense_size_limit));
  }
  if (dense_hard_limit < 1) {
    fail("dense_hard_limit", ">= 1", static_cast<double>(dense_hard_limit));
  }
  if (!(rigid_tolerance > 0.0 && rigid_tolerance <= 1e-3)) {
    fail("rigid_tolerance", "a number in (0, 1e-3]", rigid_tolerance);
  }
  if (!(lanczos_tolerance > 0.0 && lanczos_tolerance <= 1e-3)) {
    fail("lanczos_tolerance", "a number in (0, 1e-3]", lanczos_tolerance);
  }
  if (max_iterations < 1) fail("max_iterations", ">= 1", max_iterations);
  if (!(residual_tolerance > 0.0 && residual_tolerance < 1.0)) {
    fail("residual_tolerance", "a number in (0, 1)", residual_tolerance);
  }
  if (method == ModalMethod::kSparse && !std::isfinite(cutoff_frequency_hz) && max_modes == 0) {
    throw InputError(
        "ModalOptions.method: the sparse method needs a finite cutoff_frequency_hz or max_modes");
  }
}

std::size_t ModalResult::rigidCount() const {
  return static_cast<std::size_t>(std::count(rigid.begin(), rigid.end(), true));
}

std::string ModalResult::briefReport() const {
  const std::string range = std::isfinite(cutoff_frequency_hz)
                                ? fmt::format(" <= {:g} Hz", cutoff_frequency_hz)
                                : std::string();
  std::string text =
      fmt::format("{} modes{} ({} rigid, {} elastic), {}, {}", size(), range, rigidCount(),
                  elasticCount(), toString(method_used), toString(status));
  if (!message.empty()) text += ": " + message;
  return text;
}

std::string ModalResult::fullReport() const {
  std::string text = "Modal analysis\n";
  text += fmt::format("  status:            {}\n", toString(status));
  if (!message.empty()) text += fmt::format("  message:           {}\n", message);
  text += fmt::format("  method:            {}\n", toString(method_used));
  text += fmt::format("  cut-off:           {:g} Hz\n", cutoff_frequency_hz);
  text += fmt::format("  modes:             {} ({} rigid, {} elastic)\n", size(), rigidCount(),
                      elasticCount());
  if (sturm_count >= 0) text += fmt::format("  Sturm count:       {}\n", sturm_count);
  text += fmt::format("  Lanczos restarts:  {}\n", iterations);
  text += fmt::format("  stiffness scale:   {:.6g} rad^2/s^2\n", stiffness_scale);
  text += fmt::format("  max residual:      {:.3g} (scaled)\n", max_residual);
  for (Eigen::Index k = 0; k < size(); ++k) {
    text += fmt::format("  mode {:4d}: {:14.6g} Hz{}\n", k + 1, frequency_hz(k),
                        rigid[static_cast<std::size_t>(k)] ? "  (rigid)" : "");
  }
  return text;
}

ModalResult computeModes(const StructuralModel& model, const ModalOptions& options) {
  return computeModes(model.M(), model.K(), options);
}

ModalResult computeModes(const SparseMatrixd& M, const SparseMatrixd& K,
                         const ModalOptions& options) {
  options.validate();
  const ScaledPencil p = scalePencil(M, K);
  const Eigen::Index n = M.rows();
  ModalResult r;
  r.cutoff_frequency_hz = options.cutoff_frequency_hz;
  r.stiffness_scale = p.scale;
  const double omega_cut = radPerSecondFromHz(options.cutoff_frequency_hz);
  const double lambda_cut = std::isfinite(omega_cut) ? omega_cut * omega_cut / p.scale : omega_cut;
  const bool bounded = std::isfinite(lambda_cut) || options.max_modes > 0;
  bool dense = options.method == ModalMethod::kDense;
  if (options.method == ModalMethod::kAuto) dense = n <= options.dense_size_limit || !bounded;
  if (dense && n > options.dense_hard_limit) {
    throw InputError(fmt::format(
        "modal analysis: the dense method on {} DOFs (more than dense_hard_limit = {}) would "
        "need O(n^3) work; give a cut-off frequency (or max_modes) to use the sparse method",
        n, options.dense_hard_limit));
  }
  if (dense) {
    solveDense(p, lambda_cut, options, r);
  } else {
    solveSparse(p, lambda_cut, options, r);
  }
  return r;
}

long long countEigenvaluesBelow(const SparseMatrixd& M, const SparseMatrixd& K,
                                double lambda_threshold) {
  const SparseMatrixd A = K - lambda_threshold * M;
  return negativePivots(A);
}

long long countRigidModes(const SparseMatrixd& M, const SparseMatrixd& K, double rigid_tolerance) {
  const ScaledPencil p = scalePencil(M, K);
  const long long count = negativePivots(p.Ks - rigid_tolerance * p.Ms);
  if (count >= 0) return count;
  if (M.rows() > 2000) return -1;
  ModalOptions options;
  options.method = ModalMethod::kDense;
  options.rigid_tolerance = rigid_tolerance;
  const ModalResult modes = computeModes(M, K, options);
  if (modes.status == ModalStatus::kFailed) return -1;
  return static_cast<long long>(modes.rigidCount());
}

}  // namespace lvstab::structure
