// lvstab — effective-mass consistency check (seed eq. 25).
#include "lvstab/propulsion/effective_mass.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <fmt/format.h>
#include <Eigen/SparseCholesky>

namespace lvstab::propulsion {

std::string EffectiveMassReport::briefReport() const {
  if (!checked) return "effective mass not checked: " + note;
  return fmt::format(
      "effective mass positive definite: tank node {:.6g} kg structural - {:.6g} kg added, "
      "pump node {:.6g} kg structural - {:.6g} kg added (smallest pivot ratio {:.3g})",
      structural_tank_mass, added_tank_mass, structural_pump_mass, added_pump_mass,
      smallest_pivot_ratio);
}

namespace {

double smallestEntry(const Eigen::VectorXd& v) {
  double smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < v.size(); ++i) smallest = std::min(smallest, v(i));
  return smallest;
}

double largestAbsDiagonal(const SparseMatrixd& m) {
  double largest = 0.0;
  for (Eigen::Index i = 0; i < m.rows(); ++i) largest = std::max(largest, std::abs(m.coeff(i, i)));
  return largest;
}

void checkDofs(const SparseMatrixd& m, const CouplingDofs& dofs) {
  if (m.rows() != m.cols()) {
    throw InputError(
        fmt::format("effective mass: the structural mass matrix must be square, "
                    "found {} x {}",
                    m.rows(), m.cols()));
  }
  const auto check = [&](Eigen::Index dof, const char* what) {
    if (dof < 0 || dof >= m.rows()) {
      throw InputError(
          fmt::format("effective mass: {} DOF index {} out of range [0, {})", what, dof, m.rows()));
    }
  };
  check(dofs.tank, "tank");
  check(dofs.pump, "pump");
  check(dofs.chamber, "chamber");
}

}  // namespace

SparseMatrixd effectiveMass(const SparseMatrixd& structural_mass, const CouplingDofs& dofs,
                            const Matrix42d& added_mass) {
  checkDofs(structural_mass, dofs);
  // L_sp: rows 0,1 -> tank, 2 -> pump, 3 -> chamber; L_qs: columns tank, pump.
  const Eigen::Index row_dof[4] = {dofs.tank, dofs.tank, dofs.pump, dofs.chamber};
  const Eigen::Index col_dof[2] = {dofs.tank, dofs.pump};
  std::vector<Eigen::Triplet<double>> triplets;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      if (added_mass(i, j) != 0.0) {
        triplets.emplace_back(row_dof[i], col_dof[j], -added_mass(i, j));
      }
    }
  }
  SparseMatrixd correction(structural_mass.rows(), structural_mass.cols());
  correction.setFromTriplets(triplets.begin(), triplets.end());
  SparseMatrixd result = structural_mass + correction;
  return result;
}

EffectiveMassReport checkEffectiveMass(const FeedSystem& feed, const SparseMatrixd& structural_mass,
                                       const CouplingDofs& dofs, const Matrix42d& added_mass) {
  if (!added_mass.allFinite()) {
    throw InputError("effective mass: the propulsion added mass M_pq is not finite");
  }
  const SparseMatrixd mss = effectiveMass(structural_mass, dofs, added_mass);
  const SparseMatrixd correction = structural_mass - mss;  // L_sp M_pq L_qs

  EffectiveMassReport report;
  report.structural_tank_mass = structural_mass.coeff(dofs.tank, dofs.tank);
  report.added_tank_mass = correction.coeff(dofs.tank, dofs.tank);
  report.structural_pump_mass = structural_mass.coeff(dofs.pump, dofs.pump);
  report.added_pump_mass = correction.coeff(dofs.pump, dofs.pump);

  const double rho_h_at =
      feed.density() * feed.tank().liquid_height * feed.tank().area;  // liquid column, kg
  const auto fail = [&](const std::string& node, Eigen::Index dof, double structural,
                        double added) {
    throw ModelInconsistencyError(fmt::format(
        "the effective mass M_ss = M_s - L_sp M_pq L_qs (seed eq. 25) is not positive "
        "definite at node '{}' (DOF {}): structural mass {:.6g} kg, propulsion added mass "
        "{:.6g} kg (lim R(s)/s). The tank-outlet relation (seed eq. 1) assumes the tank-bottom "
        "node '{}' carries the liquid column (rho h_T A_T = {:.6g} kg here): put the liquid "
        "mass of the tank on that node in the structural model. Left as it is, the coupled "
        "problem has spurious fast real divergent roots",
        node, dof, structural, added, feed.tankNode(), rho_h_at));
  };
  // Node by node first: a non-positive diagonal names the culprit directly.
  if (!(report.structural_tank_mass - report.added_tank_mass > 0.0)) {
    fail(feed.tankNode(), dofs.tank, report.structural_tank_mass, report.added_tank_mass);
  }
  if (!(report.structural_pump_mass - report.added_pump_mass > 0.0)) {
    fail(feed.pumpNode(), dofs.pump, report.structural_pump_mass, report.added_pump_mass);
  }
  // Then the whole matrix: LDL^T of the symmetric part (x^T M_ss x > 0 for all x).
  const SparseMatrixd sym = 0.5 * (SparseMatrixd(mss.transpose()) + mss);
  Eigen::SimplicialLDLT<SparseMatrixd> ldlt(sym);
  const double mass_scale = largestAbsDiagonal(structural_mass);
  const double worst = ldlt.info() == Eigen::Success
                           ? smallestEntry(ldlt.vectorD()) / (mass_scale > 0.0 ? mass_scale : 1.0)
                           : -1.0;
  report.smallest_pivot_ratio = worst;
  if (!(worst > 0.0)) {
    // Is the structure itself indefinite? Then it is not the propulsion's doing.
    const SparseMatrixd ssym = 0.5 * (SparseMatrixd(structural_mass.transpose()) + structural_mass);
    Eigen::SimplicialLDLT<SparseMatrixd> sldlt(ssym);
    if (sldlt.info() != Eigen::Success || !(smallestEntry(sldlt.vectorD()) > 0.0)) {
      throw ModelInconsistencyError(
          "the structural mass matrix is not positive definite (a massless or negative-mass "
          "DOF?): the effective mass of seed eq. 25 cannot be checked");
    }
    // Name the coupling node whose effective/structural ratio is the smallest.
    const double tank_ratio = 1.0 - report.added_tank_mass / report.structural_tank_mass;
    const double pump_ratio = 1.0 - report.added_pump_mass / report.structural_pump_mass;
    if (tank_ratio <= pump_ratio) {
      fail(feed.tankNode(), dofs.tank, report.structural_tank_mass, report.added_tank_mass);
    }
    fail(feed.pumpNode(), dofs.pump, report.structural_pump_mass, report.added_pump_mass);
  }
  return report;
}

EffectiveMassReport checkEffectiveMass(const FeedSystem& feed, const SparseMatrixd& structural_mass,
                                       const CouplingDofs& dofs) {
  if (feed.hasMeasuredElements()) {
    checkDofs(structural_mass, dofs);
    EffectiveMassReport report;
    report.checked = false;
    report.note =
        "the feed line has a measured element, so the added mass lim R(s)/s is not known "
        "analytically; the fast method checks M_ss with the s-coefficient of its rational fit";
    report.structural_tank_mass = structural_mass.coeff(dofs.tank, dofs.tank);
    report.structural_pump_mass = structural_mass.coeff(dofs.pump, dofs.pump);
    return report;
  }
  return checkEffectiveMass(feed, structural_mass, dofs, feed.asymptoticAddedMass());
}

}  // namespace lvstab::propulsion
