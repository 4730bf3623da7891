// lvstab pogo — log det T^(s) by modes or by LU (determinant_internal.h).
#include <cmath>
#include <numbers>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "determinant_internal.h"

namespace lvstab::pogo::detail {
namespace {

/// K^ symmetric to this share of its largest entry, and Phi^T C^ Phi diagonal to this share of
/// its largest diagonal entry: the structure is classically damped (the modal route).
constexpr double kSymmetryShare = 1e-13;
constexpr double kDiagonalShare = 1e-12;

bool symmetric(const MatrixXd& a) {
  const double scale = a.cwiseAbs().maxCoeff();
  return (a - a.transpose()).cwiseAbs().maxCoeff() <= kSymmetryShare * scale;
}

/// log |det| and arg det of a square complex matrix from its LU; `ok` false when not finite
/// or exactly singular.
LogDet logDetOf(const MatrixXcd& t) {
  LogDet out;
  if (!t.allFinite()) {
    out.ok = false;
    return out;
  }
  const Eigen::PartialPivLU<MatrixXcd> lu(t);
  const MatrixXcd& f = lu.matrixLU();
  for (Eigen::Index i = 0; i < f.rows(); ++i) {
    const Complex u = f(i, i);
    if (u == Complex(0.0)) {
      out.ok = false;
      return out;
    }
    out.log_abs += std::log(std::abs(u));
    out.arg += std::arg(u);
  }
  if (lu.permutationP().determinant() < 0) out.arg += std::numbers::pi;
  return out;
}

}  // namespace

LogDeterminant::LogDeterminant(const CoupledProblem& problem, double omega_ref,
                               DeterminantRoute route)
    : problem_(problem), omega_ref_(omega_ref) {
  if (route == DeterminantRoute::kLu) return;
  const Eigen::Index n = problem.size();
  const VectorXd& d = problem.dofScale();
  const MatrixXd m = d.asDiagonal() * problem.mass() * d.asDiagonal();
  const MatrixXd k = d.asDiagonal() * problem.stiffness() * d.asDiagonal();
  const MatrixXd c = d.asDiagonal() * problem.damping() * d.asDiagonal();
  if (n < 1 || !symmetric(m) || !symmetric(k)) return;
  const Eigen::LLT<MatrixXd> llt(m);
  if (llt.info() != Eigen::Success) return;
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> modes(k, m);
  if (modes.info() != Eigen::Success) return;
  const MatrixXd& phi = modes.eigenvectors();  // Phi^T M^ Phi = I
  const MatrixXd c_modal = phi.transpose() * c * phi;
  const double c_scale = c_modal.diagonal().cwiseAbs().maxCoeff();
  const MatrixXd c_off = c_modal - MatrixXd(c_modal.diagonal().asDiagonal());
  if (c_off.cwiseAbs().maxCoeff() > kDiagonalShare * c_scale) return;
  const double w2 = omega_ref * omega_ref;
  stiffness_ = modes.eigenvalues() / w2;
  damping_ = c_modal.diagonal() / omega_ref;
  const CouplingDofs& dofs = problem.dofs();
  velocity_.resize(dofs.cols(), n);
  for (Eigen::Index j = 0; j < dofs.cols(); ++j) {
    const Eigen::Index dof = dofs.velocityDofs()[static_cast<std::size_t>(j)];
    velocity_.row(j) = (d(dof) * phi.row(dof)).cast<Complex>();
  }
  force_.resize(n, dofs.rows());
  for (Eigen::Index i = 0; i < dofs.rows(); ++i) {
    const Eigen::Index dof = dofs.forceDofs()[static_cast<std::size_t>(i)];
    force_.col(i) = (d(dof) * phi.row(dof).transpose()).cast<Complex>();
  }
  log_det_mass_ = 2.0 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  modal_ = true;
}

LogDet LogDeterminant::operator()(Complex s) const {
  if (modal_) {
    const LogDet out = byModes(s, true);
    if (out.ok) return out;
  }
  return byLu(s);
}

LogDet LogDeterminant::byLu(Complex s) const {
  MatrixXcd t;
  problem_.assembleScaled(s, omega_ref_, t);
  return logDetOf(t);
}

LogDet LogDeterminant::coupling(Complex s) const {
  if (!modal_) {
    LogDet out;
    out.ok = false;
    return out;
  }
  return byModes(s, false);
}

std::vector<Complex> LogDeterminant::zerosOfModes() const {
  std::vector<Complex> out;
  for (Eigen::Index i = 0; i < stiffness_.size(); ++i) {
    // z^2 + c z + k = 0, z = s / omega_ref
    const Complex root = std::sqrt(Complex(damping_(i) * damping_(i) - 4.0 * stiffness_(i), 0.0));
    out.push_back(omega_ref_ * 0.5 * (-damping_(i) + root));
    out.push_back(omega_ref_ * 0.5 * (-damping_(i) - root));
  }
  return out;
}

int LogDeterminant::zerosOfModesInside(double re_min, double re_max, double im_min,
                                       double im_max) const {
  int n = 0;
  for (const Complex& s : zerosOfModes())
    if (s.real() > re_min && s.real() < re_max && s.imag() > im_min && s.imag() < im_max) ++n;
  return n;
}

LogDet LogDeterminant::byModes(Complex s, bool with_modes) const {
  LogDet out;
  const Complex z = s / omega_ref_;
  const Eigen::Index n = stiffness_.size();
  VectorXcd inverse(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Complex di = z * z + z * damping_(i) + stiffness_(i);
    const double norm = std::norm(di);
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      out.ok = false;
      return out;
    }
    if (with_modes) {
      out.log_abs += 0.5 * std::log(norm);
      out.arg += std::arg(di);
    }
    inverse(i) = std::conj(di) / norm;
  }
  const MatrixXcd r = problem_.impedance(s);
  const MatrixXcd g = velocity_ * inverse.asDiagonal() * force_;
  const Eigen::Index c = r.cols();
  const MatrixXcd small = MatrixXcd::Identity(c, c) - (s / (omega_ref_ * omega_ref_)) * (g * r);
  const LogDet coupling = logDetOf(small);
  if (!coupling.ok) {
    out.ok = false;
    return out;
  }
  out.log_abs += coupling.log_abs + (with_modes ? log_det_mass_ : 0.0);
  out.arg += coupling.arg;
  if (!std::isfinite(out.log_abs) || !std::isfinite(out.arg)) out.ok = false;
  return out;
}

}  // namespace lvstab::pogo::detail
