#include "lvstab/structure/craig_bampton.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include <fmt/format.h>
#include <Eigen/SparseCholesky>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"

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

/// K 1 below this fraction of the largest diagonal stiffness (times sqrt(n)): uniform
/// translation is a rigid mode of the structure.
constexpr double kRigidTranslationTolerance = 1e-12;
/// Bytes of one stored number.
constexpr double kBytesPerNumber = 8.0;

/// The kept (boundary) and the other (interior) DOFs, with each DOF's index in its set or -1.
struct Partition {
  std::vector<Eigen::Index> boundary;
  std::vector<Eigen::Index> interior;
  std::vector<Eigen::Index> b_map;
  std::vector<Eigen::Index> i_map;
  [[nodiscard]] Eigen::Index b() const { return static_cast<Eigen::Index>(boundary.size()); }
  [[nodiscard]] Eigen::Index ni() const { return static_cast<Eigen::Index>(interior.size()); }
};

Partition partition(const StructuralModel& model, const std::vector<std::string>& kept_dofs) {
  const Eigen::Index n = model.size();
  Partition p;
  std::unordered_set<std::string> seen;
  for (const std::string& label : kept_dofs) {
    if (!seen.insert(label).second) {
      throw InputError("reduceCraigBampton: DOF '" + label + "' listed twice");
    }
    p.boundary.push_back(model.dofIndex(label));
  }
  p.b_map.assign(static_cast<std::size_t>(n), -1);
  p.i_map.assign(static_cast<std::size_t>(n), -1);
  for (Eigen::Index k = 0; k < p.b(); ++k) p.b_map[static_cast<std::size_t>(p.boundary[k])] = k;
  for (Eigen::Index k = 0; k < n; ++k) {
    if (p.b_map[static_cast<std::size_t>(k)] < 0) {
      p.i_map[static_cast<std::size_t>(k)] = p.ni();
      p.interior.push_back(k);
    }
  }
  if (p.ni() == 0) {
    throw InputError("reduceCraigBampton: every DOF is kept; nothing to reduce");
  }
  return p;
}

double estimateBytes(Eigen::Index n, Eigen::Index b, Eigen::Index ni, Eigen::Index m) {
  const double lanczos = static_cast<double>(std::max(2 * m + 1, m + 20));
  const double cols = static_cast<double>(b + m);
  return kBytesPerNumber * (2.0 * static_cast<double>(n) * cols +
                            static_cast<double>(ni) *
                                (2.0 * static_cast<double>(b) + static_cast<double>(m) + lanczos));
}

/// At most this many doublings of the cut-off look for min_interior_modes modes.
constexpr int kMaxCutoffDoublings = 40;

/// The fixed-interface modes the reduction keeps: those below the cut-off (Sturm count), at
/// least min_interior_modes (the cut-off doubled until it holds them, so that the sparse
/// eigensolver keeps a shift and a count), at most n_i; modes -1 when the count fails.
struct ModeCount {
  Eigen::Index modes = -1;
  double cutoff_hz = 0.0;       ///< the cut-off that holds them
  long long below_cutoff = -1;  ///< Sturm count at that cut-off
};

ModeCount keptModeCount(const SparseMatrixd& Mii, const SparseMatrixd& Kii,
                        const ReductionOptions& options) {
  const auto count = [&](double cutoff_hz) {
    const double omega = radPerSecondFromHz(cutoff_hz);
    return countEigenvaluesBelow(Mii, Kii, omega * omega);
  };
  ModeCount c;
  c.cutoff_hz = options.cutoff_frequency_hz;
  c.below_cutoff = count(c.cutoff_hz);
  const long long below_asked = c.below_cutoff;
  const Eigen::Index wanted = std::min(options.min_interior_modes, Mii.rows());
  for (int i = 0; i < kMaxCutoffDoublings && c.below_cutoff >= 0 &&
                  static_cast<Eigen::Index>(c.below_cutoff) < wanted;
       ++i) {
    c.cutoff_hz *= 2.0;
    c.below_cutoff = count(c.cutoff_hz);
  }
  if (c.below_cutoff < 0) return c;
  const Eigen::Index below = static_cast<Eigen::Index>(below_asked);
  c.modes = std::min(std::max(below, options.min_interior_modes), Mii.rows());
  return c;
}

/// True when K 1 = 0 to rounding: uniform translation is a rigid mode.
bool translationIsRigid(const SparseMatrixd& K) {
  const VectorXd ones = VectorXd::Ones(K.cols());
  const VectorXd k_one = K * ones;
  const double scale = K.diagonal().cwiseAbs().maxCoeff();
  return k_one.norm() <=
         kRigidTranslationTolerance * scale * std::sqrt(static_cast<double>(K.rows()));
}

/// Psi = -K_ii^-1 K_ib (one factorisation, b solves); corrected to Psi 1 = 1 when uniform
/// translation is rigid (see the header).
MatrixXd constraintModes(const SparseMatrixd& Kii, const SparseMatrixd& Kib,
                         bool rigid_translation) {
  const Eigen::Index ni = Kii.rows();
  const Eigen::Index b = Kib.cols();
  MatrixXd Psi(ni, b);
  if (b == 0) return Psi;
  Eigen::SimplicialLLT<SparseMatrixd, Eigen::Lower, Eigen::AMDOrdering<int>> llt(Kii);
  if (llt.info() != Eigen::Success) {
    throw ModelInconsistencyError(
        "reduceCraigBampton: the stiffness of the interior DOFs is singular: part of the "
        "structure is not connected to the kept DOFs");
  }
  const MatrixXd Kib_dense = MatrixXd(Kib);
  Psi = -llt.solve(Kib_dense);
  if (rigid_translation) {
    const VectorXd defect = VectorXd::Ones(ni) - Psi.rowwise().sum();
    Psi.colwise() += defect / static_cast<double>(b);
  }
  return Psi;
}

}  // namespace

void ReductionOptions::validate() const {
  if (!(std::isfinite(cutoff_frequency_hz) && cutoff_frequency_hz > 0.0)) {
    throw InputError(fmt::format(
        "ReductionOptions.cutoff_frequency_hz: expected a finite positive frequency (Hz), found {}",
        cutoff_frequency_hz));
  }
  if (min_interior_modes < 0) {
    throw InputError(fmt::format("ReductionOptions.min_interior_modes: expected >= 0, found {}",
                                 min_interior_modes));
  }
  if (!(max_memory_bytes > 0.0)) {
    throw InputError(fmt::format(
        "ReductionOptions.max_memory_bytes: expected a positive number of bytes, found {}",
        max_memory_bytes));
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

ReductionEstimate estimateCraigBampton(const StructuralModel& model,
                                       const std::vector<std::string>& kept_dofs,
                                       const ReductionOptions& options) {
  options.validate();
  const Partition p = partition(model, kept_dofs);
  const SparseMatrixd Kii = extract(model.K(), p.i_map, p.i_map, p.ni(), p.ni());
  const SparseMatrixd Mii = extract(model.M(), p.i_map, p.i_map, p.ni(), p.ni());
  ReductionEstimate e;
  e.dofs = model.size();
  e.boundary_dofs = p.b();
  e.interior_modes = keptModeCount(Mii, Kii, options).modes;
  e.bytes = e.interior_modes < 0 ? 0.0 : estimateBytes(e.dofs, p.b(), p.ni(), e.interior_modes);
  return e;
}

ReducedStructure keepInteriorModes(const ReducedStructure& reduced, Eigen::Index interior_modes) {
  const Eigen::Index b = static_cast<Eigen::Index>(reduced.boundary_dofs.size());
  const Eigen::Index m = std::clamp<Eigen::Index>(interior_modes, 0, reduced.interior_modes.size());
  const Eigen::Index r = b + m;
  const MatrixXd M = MatrixXd(reduced.model.M()).topLeftCorner(r, r);
  const MatrixXd K = MatrixXd(reduced.model.K()).topLeftCorner(r, r);
  std::vector<std::string> labels(reduced.model.dofLabels().begin(),
                                  reduced.model.dofLabels().begin() + r);
  DampingDescription damping = reduced.model.damping();
  SparseMatrixd C;
  if (damping.kind == DampingKind::kMatrix) {
    C = MatrixXd(MatrixXd(reduced.model.C()).topLeftCorner(r, r)).sparseView(0.0, 0.0);
  }
  ModalResult modes = reduced.interior_modes;
  modes.omega_squared = modes.omega_squared.head(m).eval();
  modes.omega_rad_s = modes.omega_rad_s.head(m).eval();
  modes.frequency_hz = modes.frequency_hz.head(m).eval();
  modes.generalized_mass_kg = modes.generalized_mass_kg.head(m).eval();
  modes.shapes = modes.shapes.leftCols(m).eval();
  modes.rigid.resize(static_cast<std::size_t>(m));
  StructuralModel model = StructuralModel::assemble(M.sparseView(0.0, 0.0), K.sparseView(0.0, 0.0),
                                                    std::move(labels), std::move(damping), C);
  return ReducedStructure{std::move(model), reduced.transformation.leftCols(r),
                          reduced.boundary_dofs, std::move(modes)};
}

namespace {

/// x = T q: identity on the boundary rows, [Psi Phi_i] on the interior rows.
MatrixXd transformation(const Partition& p, Eigen::Index n, const MatrixXd& Psi,
                        const MatrixXd& shapes) {
  const Eigen::Index b = p.b();
  const Eigen::Index m = shapes.cols();
  MatrixXd T = MatrixXd::Zero(n, b + m);
  for (Eigen::Index k = 0; k < b; ++k) T(p.boundary[static_cast<std::size_t>(k)], k) = 1.0;
  for (Eigen::Index r = 0; r < p.ni(); ++r) {
    const Eigen::Index row = p.interior[static_cast<std::size_t>(r)];
    if (b > 0) T.row(row).head(b) = Psi.row(r);
    if (m > 0) T.row(row).tail(m) = shapes.row(r);
  }
  return T;
}

void refuseAboveMemoryLimit(const StructuralModel& model, const ReductionEstimate& e,
                            const ReductionOptions& options) {
  if (!(e.bytes > options.max_memory_bytes)) return;
  throw InputError(fmt::format(
      "reduceCraigBampton: the structure has {} DOFs and {} fixed-interface modes at or below "
      "the cut-off {:g} Hz; the reduction's dense arrays would need {:.2f} GB, above the limit "
      "of {:.2f} GB; lower the cut-off",
      model.size(), e.interior_modes, options.cutoff_frequency_hz, e.bytes / 1e9,
      options.max_memory_bytes / 1e9));
}

/// K_r in closed form: the Schur complement S = K_bb + K_bi Psi on the boundary block,
/// diag(omega^2) on the modes, 0 between them (K_ib + K_ii Psi = 0). The congruence T^T K T
/// would leave the rounding of K_ii's huge entries in the null space of the rigid mode; with a
/// rigid translation S is projected to S 1 = 0 (P S P, P = I - 1 1^T / b), a change at the
/// rounding of K's entries.
MatrixXd reducedStiffness(const SparseMatrixd& Kbb, const SparseMatrixd& Kib, const MatrixXd& Psi,
                          const VectorXd& omega_squared, bool rigid_translation) {
  const Eigen::Index b = Kbb.rows();
  const Eigen::Index m = omega_squared.size();
  MatrixXd S = MatrixXd(Kbb);
  if (b > 0) S.noalias() += Kib.transpose() * Psi;
  const MatrixXd St = S.transpose();
  S = 0.5 * (S + St);
  if (rigid_translation) {
    const MatrixXd P =
        MatrixXd::Identity(b, b) - MatrixXd::Constant(b, b, 1.0 / static_cast<double>(b));
    const MatrixXd SP = S * P;
    S.noalias() = P * SP;
    const MatrixXd Sym = S.transpose();
    S = 0.5 * (S + Sym);
  }
  MatrixXd Kr = MatrixXd::Zero(b + m, b + m);
  Kr.topLeftCorner(b, b) = S;
  Kr.bottomRightCorner(m, m).diagonal() = omega_squared;
  return Kr;
}

}  // namespace

ReducedStructure reduceCraigBampton(const StructuralModel& model,
                                    const std::vector<std::string>& kept_dofs,
                                    const ReductionOptions& options) {
  options.validate();
  const Eigen::Index n = model.size();
  const Partition p = partition(model, kept_dofs);
  const Eigen::Index b = p.b();
  const Eigen::Index ni = p.ni();
  const SparseMatrixd Kii = extract(model.K(), p.i_map, p.i_map, ni, ni);
  const SparseMatrixd Mii = extract(model.M(), p.i_map, p.i_map, ni, ni);
  const SparseMatrixd Kib = extract(model.K(), p.i_map, p.b_map, ni, b);

  // Memory first: the Sturm count says how many modes the reduction will hold.
  ReductionEstimate estimate;
  estimate.dofs = n;
  estimate.boundary_dofs = b;
  const ModeCount count = keptModeCount(Mii, Kii, options);
  estimate.interior_modes = count.modes;
  if (estimate.interior_modes >= 0) {
    estimate.bytes = estimateBytes(n, b, ni, estimate.interior_modes);
    refuseAboveMemoryLimit(model, estimate, options);
  }

  // Fixed-interface modes (free modes, including rigid ones, when nothing is kept).
  ModalOptions modal = options.modal;
  modal.cutoff_frequency_hz = options.cutoff_frequency_hz;
  if (count.modes >= 0 && count.cutoff_hz > options.cutoff_frequency_hz) {
    // More modes than the cut-off holds: the lowest min_interior_modes, below the raised one.
    modal.cutoff_frequency_hz = count.cutoff_hz;
    if (count.below_cutoff > count.modes) modal.max_modes = static_cast<std::size_t>(count.modes);
  }
  ModalResult interior_modes = computeModes(Mii, Kii, modal);

  const bool rigid = b > 0 && translationIsRigid(model.K());
  const MatrixXd Psi = constraintModes(Kii, Kib, rigid);
  MatrixXd T = transformation(p, n, Psi, interior_modes.shapes);
  const Eigen::Index m = interior_modes.size();

  const MatrixXd Mr = congruence(model.M(), T);
  const SparseMatrixd Kbb = extract(model.K(), p.b_map, p.b_map, b, b);
  const MatrixXd Kr = reducedStiffness(Kbb, Kib, Psi, interior_modes.omega_squared, rigid);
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
  return ReducedStructure{std::move(reduced), std::move(T), p.boundary, std::move(interior_modes)};
}

}  // namespace lvstab::structure
