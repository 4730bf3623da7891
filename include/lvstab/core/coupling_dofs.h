// lvstab — where the propulsion system meets the structure: the structural DOFs of the
// feed system's tank, pump and chamber nodes (seed eq. 11).
//
// The propulsion forces act on these DOFs (F1, F2 on the tank node, F3 on the pump node,
// F4 on the chamber node) and the propulsion sees their velocities (xdot_T of the tank
// node, xdot_pump of the pump node). One type for the propulsion's effective-mass check and
// for the coupled problem.
#pragma once

#include <array>

#include <Eigen/Core>

namespace lvstab {

struct CouplingDofs {
  Eigen::Index tank = -1;     ///< DOF of FeedSystem::tankNode()
  Eigen::Index pump = -1;     ///< DOF of FeedSystem::pumpNode()
  Eigen::Index chamber = -1;  ///< DOF of FeedSystem::chamberNode()

  /// DOF on which force row i of R(s) acts: F1, F2 (tank), F3 (pump), F4 (chamber).
  [[nodiscard]] std::array<Eigen::Index, 4> forceDofs() const {
    return {tank, tank, pump, chamber};
  }
  /// DOF whose velocity is column j of R(s): xdot_T (tank), xdot_pump (pump).
  [[nodiscard]] std::array<Eigen::Index, 2> velocityDofs() const { return {tank, pump}; }

  friend bool operator==(const CouplingDofs&, const CouplingDofs&) = default;
};

}  // namespace lvstab
