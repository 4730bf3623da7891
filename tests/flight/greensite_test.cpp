// The Greensite fictitious launch vehicle (examples/greensite-lv, public data of
// AlessandroZavoli/Rocket-Attitude-Dynamics): open-loop poles against the repository's
// 6-state model written here from its README, and closed-loop stability over 0-150 s.
#include <algorithm>
#include <complex>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "flight_test_support.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

using cd = std::complex<double>;

std::map<std::string, std::vector<double>> readRows(const std::string& relative) {
  std::ifstream in(lvstab::testing::sourcePath(relative));
  std::map<std::string, std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string name;
    ss >> name;
    double v;
    while (ss >> v) rows[name].push_back(v);
  }
  return rows;
}

FlightModel greensite() {
  const std::unique_ptr<io::Document> doc =
      model::openVehicleFile(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  const std::optional<FlightModel> m = readFlight(doc->root().child("flight"));
  doc->throwIfProblems();
  return *m;
}

// x = [z, zdot, theta, thetadot, eta, etadot]:
// zddot = a1 zdot + (a1 V + a4) theta, thetaddot = (A6/V) zdot + A6 theta,
// etaddot = -omega^2 eta - 2 zeta omega etadot (zeta = 0.005).
TEST(Greensite, OpenLoopPolesMatchTheRepositoryModel) {
  const auto rows = readRows("examples/greensite-lv/GreensiteLPV_DATA.txt");
  ASSERT_EQ(rows.at("time").size(), 151u);
  const FlightModel m = greensite();
  for (std::size_t k = 1; k < 151; k += 7) {  // V = 0 at t = 0: the repository model is singular
    const double t = rows.at("time")[k];
    const double V = rows.at("V")[k], A6 = rows.at("A6")[k], a1 = rows.at("a1")[k],
                 a4 = rows.at("a4")[k], w = rows.at("omega")[k];
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6);
    A(0, 1) = 1.0;
    A(1, 1) = a1;
    A(1, 2) = a1 * V + a4;
    A(2, 3) = 1.0;
    A(3, 1) = A6 / V;
    A(3, 2) = A6;
    A(4, 5) = 1.0;
    A(5, 4) = -w * w;
    A(5, 5) = -2.0 * 0.005 * w;
    const Eigen::VectorXcd reference = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
    const LoopAnalysis r = analyze(evaluate(m.planes[0], t));
    ASSERT_EQ(r.airframe_poles.size(), 6u);
    for (Eigen::Index i = 0; i < reference.size(); ++i) {
      double best = 1e300;
      for (const Pole& p : r.airframe_poles) best = std::min(best, std::abs(p.s - reference(i)));
      EXPECT_LT(best, 1e-9 * std::max(1.0, std::abs(reference(i))))
          << "t = " << t << " pole " << reference(i);
    }
  }
}

TEST(Greensite, ClosedLoopStableAndEigenvaluesAgreeWithNyquistAtEveryTime) {
  const FlightModel m = greensite();
  AnalysisOptions options;
  options.points = 1500;
  int stable = 0;
  for (int t = 0; t <= 150; ++t) {
    const LoopAnalysis r = analyze(evaluate(m.planes[0], t), options);
    EXPECT_EQ(r.status, AnalysisStatus::kOk) << r.briefReport();
    EXPECT_EQ(r.stable_eigen, r.stable_nyquist) << r.briefReport();
    EXPECT_EQ(r.closed_loop_unstable_eigen, r.nyquist_unstable) << r.briefReport();
    stable += r.closed_loop_stable ? 1 : 0;
    // The vehicle is aerodynamically unstable: P > 0 needs N = -P counter-clockwise turns.
    if (r.closed_loop_stable) {
      EXPECT_EQ(r.nyquist_encirclements, -r.open_loop_unstable);
    }
  }
  EXPECT_EQ(stable, 151);
}

TEST(Greensite, BendingCoordinateSignMapping) {
  // lvstab q = -eta: the thrust input of the mode is +phi_tvc Tc and theta_g = theta - sigma q.
  const auto rows = readRows("examples/greensite-lv/GreensiteLPV_DATA.txt");
  const FrozenPlane p = evaluate(greensite().planes[0], 50.0);
  const SecondOrderEquations eq = buildEquations(p);
  EXPECT_NEAR(eq.b_delta(2), rows.at("phi_tvc")[50] * rows.at("Tc")[50], 1e-9);
  EXPECT_NEAR(-eq.attitude(2), rows.at("sigma_ins")[50], 1e-12);
  EXPECT_NEAR(eq.drift(2), rows.at("phi_ins")[50], 1e-12);
}

}  // namespace
}  // namespace lvstab::flight
