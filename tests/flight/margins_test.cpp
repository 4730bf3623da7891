// Robust margins against independent routes: the Nyquist distance and the disk margin against
// a fine frequency grid, the lower and upper gain margins against a bisection on the
// closed-loop eigenvalues, the grouping of the delay-induced crossings, and the evaluation
// cap of the Nyquist phase tracking on badly scaled models.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <iostream>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "flight_test_support.h"
#include "lvstab/core/balance.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

using cd = std::complex<double>;

FlightModel loadExample(const char* relative) {
  const std::unique_ptr<io::Document> doc =
      model::openVehicleFile(lvstab::testing::sourcePath(relative));
  const std::optional<FlightModel> m = readFlight(doc->root().child("flight"));
  doc->throwIfProblems();
  return *m;
}

/// L(j omega) = -C (j omega I - A)^{-1} B e^{-j omega tau}, one LU per point.
cd loopAt(const StateSpace& loop, double tau, double w) {
  const Eigen::Index n = loop.A.rows();
  Eigen::MatrixXcd M = -loop.A.cast<cd>();
  M.diagonal().array() += cd(0.0, w);
  const Eigen::VectorXcd x = M.partialPivLu().solve(loop.B.col(0).cast<cd>());
  (void)n;
  return -(loop.D(0, 0) + (loop.C.row(0).cast<cd>() * x)(0)) * std::exp(cd(0.0, -w * tau));
}

/// Minimum over a log grid of `points` frequencies in [w0, w1] of f(L).
template <class F>
double gridMinimum(const StateSpace& loop, double tau, double w0, double w1, int points, F f) {
  double best = 1e300;
  for (int i = 0; i < points; ++i) {
    const double w = w0 * std::pow(w1 / w0, static_cast<double>(i) / (points - 1));
    best = std::min(best, f(loopAt(loop, tau, w)));
  }
  return best;
}

constexpr double kGridTolerance = 1e-6;  // absolute, on quantities of order 1
constexpr int kFineGridPoints = 200000;

void expectDistanceAndDiskMarginMatchTheGrid(const FrozenPlane& p) {
  const LoopAnalysis r = analyze(p);
  ASSERT_TRUE(r.closed_loop_stable) << r.briefReport();
  const StateSpace loop = loopStateSpace(p, buildEquations(p), 0);
  const double w0 = 1e-3;
  const double w1 = r.frequency_response.back().omega_rad_s;
  const double distance = gridMinimum(loop, p.actuator_delay_s, w0, w1, kFineGridPoints,
                                      [](cd L) { return std::abs(1.0 + L); });
  const double ratio = gridMinimum(loop, p.actuator_delay_s, w0, w1, kFineGridPoints,
                                   [](cd L) { return std::abs(1.0 + L) / std::abs(1.0 - L); });
  std::cout << "t = " << p.time_s << " s: min|1+L| = " << r.nyquist_distance << " at "
            << r.nyquist_distance_omega_rad_s << " rad/s (grid " << distance
            << "), disk alpha = " << r.disk_margin << " (grid " << 2.0 * ratio << ")\n";
  EXPECT_NEAR(r.nyquist_distance, distance, kGridTolerance);
  EXPECT_LE(r.nyquist_distance, distance + 1e-12);  // refined: never above the grid minimum
  EXPECT_NEAR(r.disk_margin, 2.0 * ratio, kGridTolerance);
  EXPECT_LE(r.disk_margin, 2.0 * ratio + 1e-12);
  // The value reported is |1 + L| at the frequency reported.
  EXPECT_NEAR(std::abs(1.0 + loopAt(loop, p.actuator_delay_s, r.nyquist_distance_omega_rad_s)),
              r.nyquist_distance, 1e-12);
  // Disk margin: the gain and phase ranges it implies.
  const double a = r.disk_margin;
  ASSERT_TRUE(r.disk_gain_margin_high_db.has_value());
  EXPECT_NEAR(*r.disk_gain_margin_high_db, 20.0 * std::log10((2.0 + a) / (2.0 - a)), 1e-12);
  EXPECT_NEAR(r.disk_phase_margin_deg, 2.0 * std::atan(a / 2.0) * 180.0 / std::numbers::pi, 1e-12);
  // Both are bounded by the classical margins: |1 + L| <= |1 - (-1/k)|... at a phase crossing
  // L = -|L|, so min|1 + L| <= |1 - |L||.
  for (const Crossing& c : r.crossings) {
    if (c.gain_crossing) continue;
    const double gain = std::pow(10.0, -c.gain_db / 20.0);
    EXPECT_LE(r.nyquist_distance, std::abs(1.0 - gain) + 1e-9);
  }
}

TEST(FlightMargins, NyquistDistanceAndDiskMarginEqualTheFineGridMinimumGreensite) {
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  for (double t : {20.0, 70.0, 130.0})
    expectDistanceAndDiskMarginMatchTheGrid(evaluate(m.planes[0], t));
}

TEST(FlightMargins, NyquistDistanceAndDiskMarginEqualTheFineGridMinimumSloshEngine) {
  const FlightModel m = loadExample("examples/flight_slosh_engine.yaml");
  expectDistanceAndDiskMarginMatchTheGrid(evaluate(m.planes[0], 0.0));
}

/// Closed loop with the loop gain scaled by k: u = k delta_c (Pade delay of order 8),
/// balanced before the eigenvalue solve (unbalanced, the eigenvalues near the axis carry
/// errors of 1e-3).
bool stableWithGain(const StateSpace& loop, double k, double eps) {
  Eigen::MatrixXd A = loop.A + k * loop.B.col(0) * loop.C.row(0);
  balanceInPlace(A);
  const Eigen::VectorXcd ev = Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
  return (ev.real().array() <= eps).all();
}

/// The gain factor where the closed loop first turns unstable, walking from k = 1 by factors
/// `step` (> 1 upward, < 1 downward), then bisecting in log k.
double stabilityBoundary(const StateSpace& loop, double step, double eps) {
  double inside = 1.0;
  double outside = step;
  while (stableWithGain(loop, outside, eps)) {
    inside = outside;
    outside *= step;
    if (outside > 1e6 || outside < 1e-6) return outside;
  }
  for (int i = 0; i < 80; ++i) {
    const double mid = std::sqrt(inside * outside);
    (stableWithGain(loop, mid, eps) ? inside : outside) = mid;
  }
  return std::sqrt(inside * outside);
}

constexpr double kGainBoundaryTolerance = 1e-6;  // relative, on the gain factor

TEST(FlightMargins, LowerAndUpperGainMarginsOfGreensiteAt70sBoundTheStableGains) {
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  const FrozenPlane p = evaluate(m.planes[0], 70.0);
  const LoopAnalysis r = analyze(p);
  ASSERT_TRUE(r.closed_loop_stable);
  ASSERT_TRUE(r.rigid_lower_gain_margin_db.has_value());
  ASSERT_TRUE(r.rigid_upper_gain_margin_db.has_value());
  std::cout << "Greensite 70 s: rigid gain margins lower " << *r.rigid_lower_gain_margin_db
            << " dB, upper " << *r.rigid_upper_gain_margin_db << " dB\n";
  EXPECT_LT(*r.rigid_lower_gain_margin_db, 0.0);
  EXPECT_GT(*r.rigid_upper_gain_margin_db, 0.0);
  const StateSpace loop = loopStateSpace(p, buildEquations(p), 8);
  const double eps = 1e-9;
  const double k_hi = stabilityBoundary(loop, 1.01, eps);
  const double k_lo = stabilityBoundary(loop, 1.0 / 1.01, eps);
  std::cout << "  eigenvalue bisection: k in (" << k_lo << ", " << k_hi << ") = ("
            << 20.0 * std::log10(k_lo) << ", " << 20.0 * std::log10(k_hi) << ") dB\n";
  EXPECT_NEAR(std::pow(10.0, *r.rigid_lower_gain_margin_db / 20.0) / k_lo, 1.0,
              kGainBoundaryTolerance);
  EXPECT_NEAR(std::pow(10.0, *r.rigid_upper_gain_margin_db / 20.0) / k_hi, 1.0,
              kGainBoundaryTolerance);
  // The upper margin is the rigid GM (the delay crossings lie far above it).
  ASSERT_TRUE(r.rigid_gain_margin_db.has_value());
  EXPECT_DOUBLE_EQ(*r.rigid_upper_gain_margin_db, *r.rigid_gain_margin_db);
}

TEST(FlightMargins, DelayInducedCrossingsAreGroupedApart) {
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  const FrozenPlane p = evaluate(m.planes[0], 70.0);
  const LoopAnalysis r = analyze(p);
  int delay = 0, rigid_gain = 0;
  for (const Crossing& c : r.crossings) {
    if (c.kind == MarginKind::kDelay) {
      ++delay;
      EXPECT_FALSE(c.gain_crossing);
      // e^{-j omega tau} has turned the phase by more than 90 deg there.
      EXPECT_GT(c.omega_rad_s * p.actuator_delay_s, 0.5 * std::numbers::pi) << c.omega_rad_s;
    }
    if (c.kind == MarginKind::kRigidGain) ++rigid_gain;
  }
  // The observation: crossings at 130-1340 rad/s, spaced by about 2 pi / tau.
  EXPECT_GE(delay, 5);
  EXPECT_EQ(rigid_gain, 1);
  // Without the delay there is no delay crossing.
  FrozenPlane q = p;
  q.actuator_delay_s = 0.0;
  const LoopAnalysis r0 = analyze(q);
  for (const Crossing& c : r0.crossings) EXPECT_NE(c.kind, MarginKind::kDelay) << c.omega_rad_s;
  EXPECT_STREQ(marginKindName(MarginKind::kDelay), "delay");
}

// Badly scaled inputs that made the recursive phase tracking run for ever: the analysis ends
// (well within a minute) and a Nyquist count that used up its budget is a status, not an error.
void expectTerminatesWithStatus(const FrozenPlane& p, const char* what) {
  const auto start = std::chrono::steady_clock::now();
  AnalysisOptions options;
  options.points = 200;
  const LoopAnalysis r = analyze(p, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << what << ": " << seconds << " s, " << r.briefReport() << "\n";
  EXPECT_LT(seconds, 60.0) << what;
  if (r.status == AnalysisStatus::kNyquistIterationLimit) {
    EXPECT_FALSE(r.stable_nyquist) << what;
    EXPECT_FALSE(r.closed_loop_stable) << what;
  }
}

TEST(FlightMargins, NyquistPhaseTrackingIsCappedOnBadlyScaledModels) {
  const FrozenPlane base =
      evaluate(loadExample("examples/flight_slosh_engine.yaml").planes[0], 0.0);
  FrozenPlane a = base;
  a.velocity_m_s = 1e-300;
  expectTerminatesWithStatus(a, "aero.velocity 1e-300");
  FrozenPlane b = base;
  b.engine_inertia_kg_m2 = 1e300;
  expectTerminatesWithStatus(b, "engine.inertia_about_gimbal 1e300");
  FrozenPlane c = base;
  c.k_theta_dot = 1e308;
  expectTerminatesWithStatus(c, "autopilot.k_theta_dot 1e308");
  // The budget is a status: an evaluation limit reached gives kNyquistIterationLimit.
  EXPECT_STREQ(analysisStatusName(AnalysisStatus::kNyquistIterationLimit),
               "Nyquist phase tracking hit its evaluation limit (badly scaled model?)");
}

// The modal evaluation of L(j omega) against the LU solve per frequency: the same analysis.
void expectModalMatchesLu(const FrozenPlane& p) {
  AnalysisOptions lu_options;
  lu_options.modal_evaluation = false;
  const LoopAnalysis fast = analyze(p);
  const LoopAnalysis lu = analyze(p, lu_options);
  ASSERT_EQ(fast.frequency_response.size(), lu.frequency_response.size());
  // The modal sum cancels at high frequency (|L| ~ 1e-4 .. 1e-6 above 200 rad/s): its error
  // is absolute, ~1e-13 against the O(1) values that decide stability (|1 + L|).
  constexpr double kRelative = 1e-9, kAbsolute = 1e-11;
  for (std::size_t i = 0; i < lu.frequency_response.size(); ++i) {
    const std::complex<double> a = fast.frequency_response[i].L, b = lu.frequency_response[i].L;
    EXPECT_LE(std::abs(a - b), kRelative * std::abs(b) + kAbsolute)
        << lu.frequency_response[i].omega_rad_s;
  }
  ASSERT_EQ(fast.crossings.size(), lu.crossings.size());
  for (std::size_t i = 0; i < lu.crossings.size(); ++i) {
    EXPECT_EQ(fast.crossings[i].kind, lu.crossings[i].kind);
    EXPECT_NEAR(fast.crossings[i].omega_rad_s, lu.crossings[i].omega_rad_s,
                1e-7 * lu.crossings[i].omega_rad_s);
  }
  EXPECT_NEAR(fast.nyquist_distance, lu.nyquist_distance, 1e-9);
  EXPECT_EQ(fast.nyquist_encirclements, lu.nyquist_encirclements);
  EXPECT_EQ(fast.open_loop_unstable, lu.open_loop_unstable);
}

TEST(FlightMargins, ModalEvaluationMatchesTheLuSolve) {
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  for (double t : {0.0, 70.0, 150.0}) expectModalMatchesLu(evaluate(m.planes[0], t));
  expectModalMatchesLu(evaluate(loadExample("examples/flight_slosh_engine.yaml").planes[0], 0.0));
  // A rigid vehicle without aerodynamics: theta and z are double integrators (a defective
  // matrix), where the modal form is refused and the LU solve used.
  expectModalMatchesLu(evaluate(testing::readText(testing::rigidVehicle("")).planes[0], 0.0));
}

// A workspace reused along a sweep gives the analyses of fresh calls, bit for bit.
TEST(FlightMargins, WorkspaceReusedAlongASweepGivesTheSameAnalyses) {
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  AnalysisWorkspace workspace;
  for (double t : {0.0, 33.0, 70.0, 71.0, 150.0}) {
    const FrozenPlane p = evaluate(m.planes[0], t);
    const LoopAnalysis reused = analyze(p, AnalysisOptions{}, workspace);
    const LoopAnalysis fresh = analyze(p);
    ASSERT_EQ(reused.frequency_response.size(), fresh.frequency_response.size());
    for (std::size_t i = 0; i < fresh.frequency_response.size(); ++i) {
      EXPECT_EQ(reused.frequency_response[i].omega_rad_s, fresh.frequency_response[i].omega_rad_s);
      EXPECT_EQ(reused.frequency_response[i].L, fresh.frequency_response[i].L);
    }
    EXPECT_EQ(reused.briefReport(), fresh.briefReport());
  }
}

}  // namespace
}  // namespace lvstab::flight
