// lvstab pogo — T(s) of seed 000 eq. 11 (see coupled_problem.h).
#include "lvstab/pogo/coupled_problem.h"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "lvstab/core/error.h"

namespace lvstab::pogo {

CoupledProblem::CoupledProblem(MatrixXd mass, MatrixXd damping, MatrixXd stiffness,
                               CouplingDofs dofs, ImpedanceFunction impedance,
                               std::vector<std::string> dof_labels)
    : mass_(std::move(mass)),
      damping_(std::move(damping)),
      stiffness_(std::move(stiffness)),
      dofs_(std::move(dofs)),
      impedance_(std::move(impedance)),
      labels_(std::move(dof_labels)) {
  const Eigen::Index n = mass_.rows();
  if (n == 0 || mass_.cols() != n) {
    throw InputError(fmt::format("pogo: mass matrix must be square and non-empty, found {} x {}",
                                 mass_.rows(), mass_.cols()));
  }
  if (damping_.size() == 0) damping_ = MatrixXd::Zero(n, n);
  const auto check = [n](const MatrixXd& m, const char* name) {
    if (m.rows() != n || m.cols() != n) {
      throw InputError(fmt::format("pogo: {} matrix must be {} x {} like the mass, found {} x {}",
                                   name, n, n, m.rows(), m.cols()));
    }
    if (!m.allFinite())
      throw InputError(fmt::format("pogo: {} matrix has non-finite entries", name));
  };
  check(mass_, "mass");
  check(damping_, "damping");
  check(stiffness_, "stiffness");
  if (dofs_.rows() == 0 || dofs_.cols() == 0) {
    throw InputError(
        fmt::format("pogo: R(s) needs at least one force row and one velocity "
                    "column, found {} and {}",
                    dofs_.rows(), dofs_.cols()));
  }
  for (std::size_t k = 0; k < dofs_.forceDofs().size(); ++k) {
    if (dofs_.forceDofs()[k] < 0 || dofs_.forceDofs()[k] >= n) {
      throw InputError(fmt::format("pogo: force DOF of F{} must be in [0, {}), found {}", k + 1, n,
                                   dofs_.forceDofs()[k]));
    }
  }
  for (std::size_t k = 0; k < dofs_.velocityDofs().size(); ++k) {
    if (dofs_.velocityDofs()[k] < 0 || dofs_.velocityDofs()[k] >= n) {
      throw InputError(fmt::format("pogo: velocity DOF {} must be in [0, {}), found {}", k + 1, n,
                                   dofs_.velocityDofs()[k]));
    }
  }
  if (!impedance_) throw InputError("pogo: the impedance function R(s) is empty");
  if (!labels_.empty() && static_cast<Eigen::Index>(labels_.size()) != n) {
    throw InputError(fmt::format("pogo: {} DOF labels given for {} DOFs", labels_.size(), n));
  }
  scale_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(mass_(i, i) > 0.0)) {
      throw InputError(fmt::format("pogo: mass diagonal must be positive, found M({0},{0}) = {1}",
                                   i, mass_(i, i)));
    }
    scale_(i) = 1.0 / std::sqrt(mass_(i, i));
  }
  mass_s_ = scale_.asDiagonal() * mass_ * scale_.asDiagonal();
  damping_s_ = scale_.asDiagonal() * damping_ * scale_.asDiagonal();
  stiffness_s_ = scale_.asDiagonal() * stiffness_ * scale_.asDiagonal();
}

namespace {

void requireImpedanceSize(const CouplingDofs& dofs, const Eigen::Ref<const MatrixXcd>& r) {
  if (r.rows() != dofs.rows() || r.cols() != dofs.cols()) {
    throw InternalError(fmt::format(
        "pogo: R is {} x {}, but the coupling DOFs have {} force rows and {} velocity columns",
        r.rows(), r.cols(), dofs.rows(), dofs.cols()));
  }
}

}  // namespace

MatrixXcd CoupledProblem::impedance(Complex s) const {
  MatrixXcd r = impedance_(s);
  requireImpedanceSize(dofs_, r);
  return r;
}

MatrixXcd CoupledProblem::impedanceDerivative(Complex s, double omega_ref) const {
  if (derivative_) {
    MatrixXcd dr = derivative_(s);
    requireImpedanceSize(dofs_, dr);
    return dr;
  }
  const auto stencil = [&](double h) {
    const Complex ih(0.0, h);
    const MatrixXcd d = (impedance(s + h) - impedance(s - h)) -
                        Complex(0.0, 1.0) * (impedance(s + ih) - impedance(s - ih));
    return MatrixXcd(d / (4.0 * h));
  };
  // Step refined until two steps agree: near a pole of R at distance d the stencil needs
  // h << d.
  double h = 1e-5 * std::max(std::abs(s), 1e-2 * omega_ref);
  MatrixXcd coarse = stencil(h);
  const double h_min = 1e-11 * std::max(std::abs(s), 1e-2 * omega_ref);
  while (h > h_min) {
    MatrixXcd fine = stencil(h / 8.0);
    if ((fine - coarse).norm() <= 1e-7 * fine.norm() || !fine.allFinite()) return fine;
    coarse = fine;
    h /= 8.0;
  }
  return coarse;
}

void CoupledProblem::assembleScaled(Complex s, double omega_ref,
                                    const Eigen::Ref<const MatrixXcd>& r, MatrixXcd& t) const {
  requireImpedanceSize(dofs_, r);
  const double w2 = omega_ref * omega_ref;
  const Complex z = s / omega_ref;
  t.resize(size(), size());
  t = (z * z) * mass_s_.cast<Complex>() + (z / omega_ref) * damping_s_.cast<Complex>() +
      (1.0 / w2) * stiffness_s_.cast<Complex>();
  for (Eigen::Index i = 0; i < dofs_.rows(); ++i) {
    const Eigen::Index row = dofs_.forceDofs()[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < dofs_.cols(); ++j) {
      const Eigen::Index col = dofs_.velocityDofs()[static_cast<std::size_t>(j)];
      t(row, col) -= s * r(i, j) * scale_(row) * scale_(col) / w2;
    }
  }
}

void CoupledProblem::assembleScaled(Complex s, double omega_ref, MatrixXcd& t) const {
  assembleScaled(s, omega_ref, impedance(s), t);
}

MatrixXcd CoupledProblem::impedanceDerivativeCentral(Complex s, double omega_ref) const {
  constexpr double kStepShare = 1e-8;
  const double h = kStepShare * std::max(std::abs(s), 1e-2 * omega_ref);
  return MatrixXcd((impedance(s + h) - impedance(s - h)) / (2.0 * h));
}

void CoupledProblem::assembleScaledWithDerivative(Complex s, double omega_ref, MatrixXcd& t,
                                                  MatrixXcd& dt) const {
  assembleScaledWithDerivative(s, omega_ref, impedance(s), impedanceDerivative(s, omega_ref), t,
                               dt);
}

void CoupledProblem::assembleScaledForNewton(Complex s, double omega_ref, MatrixXcd& t,
                                             MatrixXcd& dt) const {
  assembleScaledWithDerivative(s, omega_ref, impedance(s), impedanceDerivativeCentral(s, omega_ref),
                               t, dt);
}

void CoupledProblem::assembleScaledWithDerivative(Complex s, double omega_ref,
                                                  const Eigen::Ref<const MatrixXcd>& r,
                                                  const Eigen::Ref<const MatrixXcd>& dr,
                                                  MatrixXcd& t, MatrixXcd& dt) const {
  assembleScaled(s, omega_ref, r, t);
  requireImpedanceSize(dofs_, dr);
  const double w2 = omega_ref * omega_ref;
  dt.resize(size(), size());
  dt = (2.0 * s / w2) * mass_s_.cast<Complex>() + (1.0 / w2) * damping_s_.cast<Complex>();
  for (Eigen::Index i = 0; i < dofs_.rows(); ++i) {
    const Eigen::Index row = dofs_.forceDofs()[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < dofs_.cols(); ++j) {
      const Eigen::Index col = dofs_.velocityDofs()[static_cast<std::size_t>(j)];
      dt(row, col) -= (r(i, j) + s * dr(i, j)) * scale_(row) * scale_(col) / w2;
    }
  }
}

MatrixXcd CoupledProblem::newtonDerivative(Complex s, double omega_ref) const {
  if (!newton_derivative_) return impedanceDerivative(s, omega_ref);
  MatrixXcd dr = newton_derivative_(s);
  requireImpedanceSize(dofs_, dr);
  return dr;
}

void CoupledProblem::assembleScaledForNewtonStep(Complex s, double omega_ref, MatrixXcd& t,
                                                 MatrixXcd& dt) const {
  assembleScaledWithDerivative(s, omega_ref, impedance(s), newtonDerivative(s, omega_ref), t, dt);
}

CoupledProblem CoupledProblem::withImpedance(ImpedanceFunction impedance,
                                             ImpedanceFunction derivative) const {
  CoupledProblem p(mass_, damping_, stiffness_, dofs_, std::move(impedance), labels_);
  p.derivative_ = std::move(derivative);
  return p;
}

CoupledProblem CoupledProblem::withNewtonDerivative(
    ImpedanceFunction approximate_derivative) const {
  CoupledProblem p = *this;
  p.newton_derivative_ = std::move(approximate_derivative);
  return p;
}

}  // namespace lvstab::pogo
