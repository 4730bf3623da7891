// The fit as the guides evaluate it (fast_method.h: fittedProblem, withFittedNewtonDerivative
// pack the residues into one real matrix, conjugate pairs as one pair of columns): the same
// R(s) and R'(s) as ImpedanceFit::evaluate / derivative, which sum pole by pole, on a hand-made
// fit whose poles are neither all paired nor all of full rank, on the fast method's fit of the
// one-system example and on the state-space form of the two-propellant example.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/state_space_fit.h"
#include "lvstab/pogo/vehicle.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

// Two summation orders of the same terms: round-off of the largest term (the terms of a
// 142-pole form near a pole are up to ~1e3 times R itself).
constexpr double kSameSum = 1e-12;

const std::vector<Complex>& points() {
  static const std::vector<Complex> s = {Complex(0.0, 35.0), Complex(-4.0, 200.0),
                                         Complex(-150.0, 60.0), Complex(3.0, -50.0),
                                         Complex(-161.0, 0.0)};
  return s;
}

/// The largest term's size at s: the scale of the round-off of either sum.
double termScale(const ImpedanceFit& fit, Complex s, bool derivative) {
  double scale = (derivative ? fit.M_pq : MatrixXd(std::abs(s) * fit.M_pq + fit.D_pq)).norm();
  for (Eigen::Index k = 0; k < fit.poles.size(); ++k) {
    const double d = std::abs(s - fit.poles(k));
    scale = std::max(scale,
                     fit.residues[static_cast<std::size_t>(k)].norm() / (derivative ? d * d : d));
  }
  return scale;
}

void expectSameAsTheFit(const CoupledProblem& problem, const ImpedanceFit& fit,
                        const std::string& what) {
  const CoupledProblem packed = fittedProblem(problem, fit);
  const CoupledProblem guided = withFittedNewtonDerivative(problem, fit);
  const double omega_ref = 377.0;
  for (const Complex s : points()) {
    const MatrixXcd r = fit.evaluate(s);
    const MatrixXcd dr = fit.derivative(s);
    EXPECT_LE((packed.impedance(s) - r).norm(), kSameSum * termScale(fit, s, false))
        << what << " R at " << s;
    EXPECT_LE((packed.impedanceDerivative(s, omega_ref) - dr).norm(),
              kSameSum * termScale(fit, s, true))
        << what << " R' at " << s;
    EXPECT_LE((guided.newtonDerivative(s, omega_ref) - dr).norm(),
              kSameSum * termScale(fit, s, true))
        << what << " Newton's R' at " << s;
  }
}

CoupledProblem exampleProblem(const model::Vehicle& v) {
  return coupledProblem(*v.structure, *v.propulsion);
}

// A pair with conjugate residues, a complex pole without its conjugate, a real pole with a
// complex residue, a pair whose residues are not conjugate and a rank-0 pole.
TEST(PackedFit, HandMadeFitWithPairedUnpairedAndZeroTerms) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const CoupledProblem problem = exampleProblem(v);
  const Eigen::Index rows = problem.dofs().rows();
  const Eigen::Index cols = problem.dofs().cols();
  ImpedanceFit fit;
  fit.M_pq = MatrixXd::Constant(rows, cols, 2.0);
  fit.D_pq = MatrixXd::Constant(rows, cols, -3.0);
  const std::vector<Complex> poles = {
      Complex(-2.0, 40.0),  Complex(-2.0, -40.0),  Complex(-5.0, 120.0), Complex(-30.0, 0.0),
      Complex(-1.0, 300.0), Complex(-1.0, -300.0), Complex(-8.0, 90.0),  Complex(-8.0, -90.0)};
  fit.poles = Eigen::Map<const VectorXcd>(poles.data(), static_cast<Eigen::Index>(poles.size()));
  for (std::size_t k = 0; k < poles.size(); ++k) {
    MatrixXcd c(rows, cols);
    for (Eigen::Index i = 0; i < c.size(); ++i)
      c(i) = Complex(1.0 + static_cast<double>(i + k), 0.5 * static_cast<double>(k) - 1.0);
    fit.residues.push_back(c);
    fit.ranks.push_back(1);
  }
  fit.residues[1] = fit.residues[0].conjugate();        // a true pair
  fit.residues[5] = 2.0 * fit.residues[4].conjugate();  // not conjugate: two terms
  fit.residues[7] = MatrixXcd::Zero(rows, cols);        // rank 0
  fit.ranks[7] = 0;
  expectSameAsTheFit(problem, fit, "hand-made");
}

TEST(PackedFit, FastMethodFitOfTheOneSystemExample) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const CoupledProblem problem = exampleProblem(v);
  const FastResult fast = solveFast(problem, v.pogo.options.band, v.pogo.options.fast);
  ASSERT_GT(fast.fit.poles.size(), 0);
  expectSameAsTheFit(problem, fast.fit, "stage1_60s fit");
}

TEST(PackedFit, StateSpaceFormOfTheTwoPropellantExample) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_lox_kerosene.yaml"));
  const CoupledProblem problem = exampleProblem(v);
  const StateSpaceFitResult ss =
      stateSpaceFit(*v.propulsion, v.pogo.options.band, v.pogo.options.fast.rank_tolerance);
  ASSERT_TRUE(ss.fit) << ss.message;
  expectSameAsTheFit(problem, ss.fit->fit, "stage1_lox_kerosene state space");
}

}  // namespace
}  // namespace lvstab::pogo
