#include "lvstab/structure/structural_model.h"

#include <cmath>
#include <unordered_set>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/structure/modal_analysis.h"
#include "lvstab/structure/modal_damping.h"

namespace lvstab::structure {

DampingDescription DampingDescription::modal(std::vector<double> ratios) {
  DampingDescription d;
  d.kind = DampingKind::kModal;
  d.modal_ratios = std::move(ratios);
  return d;
}

DampingDescription DampingDescription::rayleigh(double alpha_per_s, double beta_s) {
  DampingDescription d;
  d.kind = DampingKind::kRayleigh;
  d.rayleigh_alpha_per_s = alpha_per_s;
  d.rayleigh_beta_s = beta_s;
  return d;
}

DampingDescription DampingDescription::matrix() {
  DampingDescription d;
  d.kind = DampingKind::kMatrix;
  return d;
}

double DampingDescription::ratioOfElasticMode(std::size_t k) const {
  if (kind != DampingKind::kModal) {
    throw InputError("modal damping ratio asked of a structure with " + describe() + " damping");
  }
  if (modal_ratios.size() == 1) return modal_ratios.front();
  if (k < modal_ratios.size()) return modal_ratios[k];
  throw InputError(fmt::format("modal damping: no ratio for elastic mode {} (the list has {})",
                               k + 1, modal_ratios.size()));
}

std::string DampingDescription::describe() const {
  switch (kind) {
    case DampingKind::kNone:
      return "none";
    case DampingKind::kModal:
      if (modal_ratios.size() == 1) return fmt::format("modal {:g}", modal_ratios.front());
      return fmt::format("modal ({} ratios)", modal_ratios.size());
    case DampingKind::kRayleigh:
      return fmt::format("rayleigh alpha={:g} 1/s, beta={:g} s", rayleigh_alpha_per_s,
                         rayleigh_beta_s);
    case DampingKind::kMatrix:
      return "matrix";
  }
  return "?";
}

StructuralModel StructuralModel::assemble(SparseMatrixd M, SparseMatrixd K,
                                          std::vector<std::string> dof_labels,
                                          DampingDescription damping, SparseMatrixd explicit_C) {
  const Eigen::Index n = M.rows();
  if (n == 0) throw InputError("structural model: no DOF");
  if (M.cols() != n || K.rows() != n || K.cols() != n) {
    throw InputError(
        fmt::format("structural model: M is {} x {} and K is {} x {}; both must be "
                    "square and of the same size",
                    M.rows(), M.cols(), K.rows(), K.cols()));
  }
  if (static_cast<Eigen::Index>(dof_labels.size()) != n) {
    throw InputError(
        fmt::format("structural model: {} DOF labels for {} DOFs", dof_labels.size(), n));
  }
  std::unordered_set<std::string> seen;
  for (const std::string& label : dof_labels) {
    if (label.empty()) throw InputError("structural model: empty DOF label");
    if (!seen.insert(label).second) {
      throw InputError("structural model: DOF label '" + label + "' given twice");
    }
  }
  if (damping.kind == DampingKind::kMatrix) {
    if (explicit_C.rows() != n || explicit_C.cols() != n) {
      throw InputError(fmt::format("structural model: damping matrix is {} x {}, expected {} x {}",
                                   explicit_C.rows(), explicit_C.cols(), n, n));
    }
  } else if (explicit_C.size() != 0) {
    throw InputError("structural model: a damping matrix given with " + damping.describe() +
                     " damping");
  }
  for (double zeta : damping.modal_ratios) {
    if (!(zeta >= 0.0 && zeta < 1.0)) {
      throw InputError(fmt::format("structural model: modal damping ratio {} not in [0, 1)", zeta));
    }
  }
  if (damping.kind == DampingKind::kModal && damping.modal_ratios.empty()) {
    throw InputError("structural model: modal damping without a ratio");
  }
  if (damping.kind == DampingKind::kRayleigh &&
      !(damping.rayleigh_alpha_per_s >= 0.0 && damping.rayleigh_beta_s >= 0.0 &&
        std::isfinite(damping.rayleigh_alpha_per_s) && std::isfinite(damping.rayleigh_beta_s))) {
    throw InputError("structural model: Rayleigh alpha and beta must be finite and >= 0");
  }

  StructuralModel model;
  M.makeCompressed();
  K.makeCompressed();
  model.M_.swap(M);  // Eigen 3.4's SparseMatrix has no move assignment
  model.K_.swap(K);
  model.labels_ = std::move(dof_labels);
  for (std::size_t i = 0; i < model.labels_.size(); ++i) {
    model.index_of_label_.emplace(model.labels_[i], static_cast<Eigen::Index>(i));
  }
  model.damping_ = std::move(damping);
  switch (model.damping_.kind) {
    case DampingKind::kNone:
      model.C_ = SparseMatrixd(n, n);
      break;
    case DampingKind::kRayleigh:
      model.C_ = model.damping_.rayleigh_alpha_per_s * model.M_ +
                 model.damping_.rayleigh_beta_s * model.K_;
      break;
    case DampingKind::kMatrix:
      model.C_.swap(explicit_C);
      break;
    case DampingKind::kModal: {
      if (n > kModalDampingAssemblyLimit) {
        model.damping_assembled_ = false;
        model.C_ = SparseMatrixd(n, n);
        break;
      }
      ModalOptions options;
      options.method = ModalMethod::kDense;
      const ModalResult modes = computeModes(model.M_, model.K_, options);
      if (modes.status == ModalStatus::kFailed) {
        throw ModelInconsistencyError("structural model: modal damping: " + modes.message);
      }
      const std::size_t ratios = model.damping_.modal_ratios.size();
      if (ratios != 1 && ratios < modes.elasticCount()) {
        throw InputError(
            fmt::format("structural model: modal damping lists {} ratios for {} elastic modes",
                        ratios, modes.elasticCount()));
      }
      const ModalDampingFactor factor = modalDampingFactor(model.M_, modes, model.damping_);
      const MatrixXd dense = factor.dense();
      model.C_ = dense.sparseView(0.0, 0.0);
      break;
    }
  }
  model.C_.makeCompressed();
  return model;
}

const SparseMatrixd& StructuralModel::C() const {
  if (!damping_assembled_) {
    throw InputError(fmt::format(
        "the modal damping matrix of a structure with {} DOFs (more than {}) is not assembled: "
        "reduce the structure first (Craig-Bampton with a cut-off frequency) or use the "
        "low-rank modal damping factor",
        size(), kModalDampingAssemblyLimit));
  }
  return C_;
}

std::optional<Eigen::Index> StructuralModel::findDof(std::string_view label) const {
  const auto it = index_of_label_.find(std::string(label));
  if (it == index_of_label_.end()) return std::nullopt;
  return it->second;
}

Eigen::Index StructuralModel::dofIndex(std::string_view label) const {
  if (const std::optional<Eigen::Index> index = findDof(label)) return *index;
  std::string known;
  const std::size_t shown = std::min<std::size_t>(labels_.size(), 12);
  for (std::size_t i = 0; i < shown; ++i) known += (i ? ", " : "") + labels_[i];
  if (shown < labels_.size()) known += fmt::format(", ... ({} in all)", labels_.size());
  throw InputError("unknown structural DOF '" + std::string(label) + "' (known: " + known + ")");
}

double StructuralModel::rigidBodyMass() const {
  const VectorXd ones = VectorXd::Ones(size());
  return ones.dot(M_ * ones);
}

}  // namespace lvstab::structure
