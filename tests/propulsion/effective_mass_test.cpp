// Tests of the effective-mass consistency check (seed eq. 25).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <vector>

#include "lvstab/model/vehicle_file.h"
#include "lvstab/propulsion/effective_mass.h"
#include "lvstab/propulsion/reader.h"
#include "test_support.h"

namespace lvstab::propulsion {
namespace {

using ::testing::HasSubstr;

FeedSystem exampleSystem() {
  const std::unique_ptr<io::Document> doc =
      model::openVehicleFile(testing::testDataPath("propulsion/lox_four_engines.yaml"));
  std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nullptr);
  doc->throwIfProblems();
  return std::move(*feed);
}

// A 5-node longitudinal chain: 0 nose, 1 lox_tank_bottom, 2 lox_pump, 3 engine_mount, 4 aft.
SparseMatrixd chainMass(double tank_node_mass) {
  const std::vector<double> masses = {4000.0, tank_node_mass, 1500.0, 3000.0, 2000.0};
  SparseMatrixd m(5, 5);
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < 5; ++i) t.emplace_back(i, i, masses[static_cast<std::size_t>(i)]);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

TEST(EffectiveMass, TankNodeCarryingTheLiquidPasses) {
  const FeedSystem feed = exampleSystem();
  const double liquid = feed.density() * feed.tank().liquid_height * feed.tank().area;
  const CouplingDofs dofs{1, 2, 3};
  const EffectiveMassReport r = checkEffectiveMass(feed, chainMass(5000.0 + liquid), dofs);
  EXPECT_GT(r.smallest_pivot_ratio, 0.0);
  // By hand at order s: the tank column inertance L_T = rho h / A_T and the first quarter
  // segment's inertance L_1 share the column's pressure rho h (1 - A_1/A_T) xddot_T.
  const double rho = 1140.0, h = 10.5, at = 9.1, a1 = 0.13;
  const double lt = rho * h / at, l1 = rho * 3.0 / 0.13, a = rho * h * (1.0 - a1 / at);
  const double q1 = a / (lt + l1);
  const double by_hand = rho * h * (q1 + a1) + a1 * (a - lt * q1);
  EXPECT_NEAR(r.added_tank_mass, by_hand, 1e-12 * by_hand);
  EXPECT_LT(r.added_tank_mass, liquid);
  EXPECT_NE(r.briefReport().find("positive definite"), std::string::npos);
  // M_ss by definition: only the coupling entries change.
  const MatrixXd m = feed.asymptoticAddedMass();
  const Eigen::MatrixXd mss = Eigen::MatrixXd(effectiveMass(chainMass(1.0), dofs, m));
  Eigen::MatrixXd expected = Eigen::MatrixXd(chainMass(1.0));
  expected(1, 1) -= m(0, 0) + m(1, 0);
  expected(1, 2) -= m(0, 1) + m(1, 1);
  expected(2, 1) -= m(2, 0);
  expected(2, 2) -= m(2, 1);
  expected(3, 1) -= m(3, 0);
  expected(3, 2) -= m(3, 1);
  EXPECT_TRUE(testing::matricesNear(mss, expected, 1e-12, testing::Tolerance::kRelative));
}

TEST(EffectiveMass, TankNodeWithoutTheLiquidIsRejected) {
  const FeedSystem feed = exampleSystem();
  try {
    (void)checkEffectiveMass(feed, chainMass(5000.0), CouplingDofs{1, 2, 3});
    FAIL() << "accepted an indefinite effective mass";
  } catch (const ModelInconsistencyError& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr("node 'lox_tank_bottom' (DOF 1)"));
    EXPECT_THAT(what, HasSubstr("structural mass 5000 kg"));
    EXPECT_THAT(what, HasSubstr("propulsion added mass"));
    EXPECT_THAT(what, HasSubstr("carries the liquid column"));
  }
}

TEST(EffectiveMass, IndefiniteOnlyThroughTheCouplingBlock) {
  // Diagonals positive, but the off-diagonal coupling makes sym(M_ss) indefinite.
  const FeedSystem feed = exampleSystem();
  MatrixXd m = MatrixXd::Zero(4, 2);
  m(0, 0) = 900.0;   // tank-tank
  m(0, 1) = 5000.0;  // tank row, pump column
  m(2, 0) = 5000.0;  // pump row, tank column
  m(2, 1) = 100.0;
  SparseMatrixd s = chainMass(1000.0);
  try {
    (void)checkEffectiveMass(feed, s, CouplingDofs{1, 2, 3}, m);
    FAIL() << "accepted an indefinite effective mass";
  } catch (const ModelInconsistencyError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("node 'lox_tank_bottom'"));
  }
  EXPECT_THROW((void)checkEffectiveMass(feed, s, CouplingDofs{1, 2, 7}, m), InputError);
}

TEST(EffectiveMass, MeasuredElementIsReportedAsNotChecked) {
  FeedSystemDescription d = exampleSystem().description();
  MeasuredElement m;
  m.source = "table";
  for (int k = 0; k < 5; ++k) {
    m.frequency_hz.push_back(10.0 * k);
    m.transfer.push_back(Matrix2cd::Identity());
  }
  d.feedline.back() = m;
  const FeedSystem feed(d);
  const EffectiveMassReport r = checkEffectiveMass(feed, chainMass(5000.0), CouplingDofs{1, 2, 3});
  EXPECT_FALSE(r.checked);
  EXPECT_THAT(r.briefReport(), HasSubstr("not checked"));
  // With an M_pq given (e.g. from a fit) the check is made.
  MatrixXd fitted = MatrixXd::Zero(4, 2);
  fitted(0, 0) = 9000.0;
  EXPECT_THROW((void)checkEffectiveMass(feed, chainMass(5000.0), CouplingDofs{1, 2, 3}, fitted),
               ModelInconsistencyError);
}

}  // namespace
}  // namespace lvstab::propulsion
