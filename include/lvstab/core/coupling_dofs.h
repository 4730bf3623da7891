// lvstab — where the propulsion system meets the structure: the structural DOFs on which
// the rows of R(s) act (forces) and whose velocities are its columns (seed eq. 11).
//
// T(s) = s^2 M + s C + K - s L_sp R(s) L_qs: L_sp (n x rows) puts force row i on
// forceDofs()[i], L_qs (cols x n) picks the velocity of velocityDofs()[j] for column j. For
// one feed system the rows are F1, F2 (tank node), F3 (pump node), F4 (chamber node) and the
// columns the velocities of the tank node, the pump node and then every other node a feed
// element moves with (FeedSystem::velocityNodes()). Several feed systems or engines add rows
// and columns to the same two lists. One type for the propulsion's effective-mass check and
// for the coupled problem.
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

namespace lvstab {

class CouplingDofs {
 public:
  CouplingDofs() = default;
  /// The seed's single feed system with its two velocity columns: forces on
  /// {tank, tank, pump, chamber}, velocities of {tank, pump}.
  CouplingDofs(Eigen::Index tank, Eigen::Index pump, Eigen::Index chamber)
      : force_dofs_{tank, tank, pump, chamber}, velocity_dofs_{tank, pump} {}
  /// General lists: row i of R(s) acts on force_dofs[i], column j is the velocity of
  /// velocity_dofs[j].
  CouplingDofs(std::vector<Eigen::Index> force_dofs, std::vector<Eigen::Index> velocity_dofs)
      : force_dofs_(std::move(force_dofs)), velocity_dofs_(std::move(velocity_dofs)) {}

  /// DOF on which force row i of R(s) acts.
  [[nodiscard]] const std::vector<Eigen::Index>& forceDofs() const { return force_dofs_; }
  /// DOF whose velocity is column j of R(s).
  [[nodiscard]] const std::vector<Eigen::Index>& velocityDofs() const { return velocity_dofs_; }
  /// Rows and columns R(s) must have.
  [[nodiscard]] Eigen::Index rows() const { return static_cast<Eigen::Index>(force_dofs_.size()); }
  [[nodiscard]] Eigen::Index cols() const {
    return static_cast<Eigen::Index>(velocity_dofs_.size());
  }

  /// L_sp, n x rows(): a 1 at (forceDofs()[i], i).
  [[nodiscard]] Eigen::MatrixXd forceSelection(Eigen::Index n) const {
    Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, rows());
    for (Eigen::Index i = 0; i < rows(); ++i) l(force_dofs_[static_cast<std::size_t>(i)], i) = 1.0;
    return l;
  }
  /// L_qs, cols() x n: a 1 at (j, velocityDofs()[j]).
  [[nodiscard]] Eigen::MatrixXd velocitySelection(Eigen::Index n) const {
    Eigen::MatrixXd l = Eigen::MatrixXd::Zero(cols(), n);
    for (Eigen::Index j = 0; j < cols(); ++j)
      l(j, velocity_dofs_[static_cast<std::size_t>(j)]) = 1.0;
    return l;
  }

  friend bool operator==(const CouplingDofs&, const CouplingDofs&) = default;

 private:
  std::vector<Eigen::Index> force_dofs_;
  std::vector<Eigen::Index> velocity_dofs_;
};

}  // namespace lvstab
