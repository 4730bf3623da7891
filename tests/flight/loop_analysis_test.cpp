// Margins, Nyquist count and the loop transfer function against independent routes.
#include <cmath>
#include <complex>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "flight/equations_internal.h"
#include "flight_test_support.h"
#include "lvstab/core/error.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

using testing::directResponse;
using testing::readText;
using testing::rigidVehicle;
using cd = std::complex<double>;
constexpr double kPi = std::numbers::pi;

// L(s) = mu_c (K_theta + K_thetadot s) e^{-s tau} / s^2 with a very fast actuator: the gain
// crossover solves w^4 = mu_c^2 (K^2 + Kd^2 w^2), PM = atan(Kd w / K) - w tau, the delay
// margin is PM / w, and the phase crossover solves atan(Kd w / K) = w tau.
TEST(FlightLoop, MarginsOfAKnownLoop) {
  const double K = 1.0, Kd = 0.3, tau = 0.04;
  std::string text = rigidVehicle("  autopilot: {k_theta: 1.0, k_theta_dot: 0.3}\n");
  text.replace(text.find("{omega: 60.0, damping: 0.7, delay: 0.0}"), 39,
               "{omega: 1.0e5, damping: 0.7, delay: 0.04, pade_order: 6}");
  const FrozenPlane p = evaluate(readText(text).planes[0], 0.0);
  const double mu = p.muC();
  const double w2 =
      0.5 * (mu * mu * Kd * Kd + std::sqrt(std::pow(mu * Kd, 4) + 4 * mu * mu * K * K));
  const double wc = std::sqrt(w2);
  const double pm_deg = (std::atan(Kd * wc / K) - wc * tau) * 180.0 / kPi;
  // Phase crossover by bisection on g(w) = atan(Kd w / K) - w tau (root above wc).
  double a = wc, b = 1000.0;
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    ((std::atan(Kd * m / K) - m * tau) > 0 ? a : b) = m;
  }
  const double wp = 0.5 * (a + b);
  const double gm_db = -20.0 * std::log10(mu * std::sqrt(K * K + Kd * Kd * wp * wp) / (wp * wp));

  AnalysisOptions options;
  options.omega_max_rad_s = 500.0;
  const LoopAnalysis r = analyze(p, options);
  ASSERT_TRUE(r.rigid_phase_margin_deg.has_value());
  ASSERT_TRUE(r.rigid_gain_margin_db.has_value());
  // Actuator at 1e5 rad/s: its phase lag 2 zeta w / w_a ~ 1e-4 rad sets the tolerance.
  EXPECT_NEAR(*r.rigid_phase_margin_deg, pm_deg, 0.02);
  EXPECT_NEAR(*r.rigid_gain_margin_db, gm_db, 0.01);
  ASSERT_TRUE(r.delay_margin_s.has_value());
  EXPECT_NEAR(*r.delay_margin_s, pm_deg * kPi / 180.0 / wc, 1e-4);
  bool found_wc = false;
  for (const Crossing& c : r.crossings) {
    if (c.gain_crossing && std::abs(c.omega_rad_s - wc) < 1e-3 * wc) found_wc = true;
  }
  EXPECT_TRUE(found_wc);
  EXPECT_TRUE(r.closed_loop_stable);
  EXPECT_EQ(r.status, AnalysisStatus::kOk);
  // The delay margin is real: adding it (a little more) destabilizes the loop.
  FrozenPlane q = p;
  q.actuator_delay_s = tau + 1.05 * *r.delay_margin_s;
  const LoopAnalysis r2 = analyze(q, options);
  EXPECT_FALSE(r2.stable_eigen);
  EXPECT_FALSE(r2.stable_nyquist);
  q.actuator_delay_s = tau + 0.95 * *r.delay_margin_s;
  EXPECT_TRUE(analyze(q, options).closed_loop_stable);
}

// The loop transfer function from the state space against the transfer-function algebra
// evaluated directly at s = j omega.
void expectLoopMatchesDirectAlgebra(const FrozenPlane& p, const std::vector<double>& omegas) {
  const SecondOrderEquations eq = buildEquations(p);
  const StateSpace loop = loopStateSpace(p, eq, 0);
  const int n = eq.size();
  for (double w : omegas) {
    const cd s(0.0, w);
    const Eigen::VectorXcd X = directResponse(eq, s);  // per unit delta
    Eigen::VectorXcd xs(2 * n);
    xs << X, s * X;
    const cd theta_g = (eq.attitude.cast<cd>() * xs)(0);
    const cd rate = (eq.rate.cast<cd>() * xs)(0);
    const cd zd = (eq.drift.cast<cd>() * xs)(0);
    const cd zdd = (eq.drift_rate.cast<cd>() * xs)(0);
    const double wa = p.actuator_omega_rad_s, za = p.actuator_damping;
    const cd actuator =
        wa * wa / (s * s + 2.0 * za * wa * s + wa * wa) * std::exp(-s * p.actuator_delay_s);
    cd filter = 1.0;
    for (const FrozenPlane::Section& f : p.filter) {
      filter *= (f.b2 * s * s + f.b1 * s + f.b0) / (f.a2 * s * s + f.a1 * s + f.a0);
    }
    const cd expected =
        filter * (p.k_theta * theta_g + p.k_theta_dot * rate + p.k_z * zd + p.k_z_dot * zdd) *
        actuator;
    const cd got = openLoopResponse(loop, p.actuator_delay_s, w);
    EXPECT_TRUE(lvstab::testing::relativelyNear(got, expected, 1e-9)) << "w = " << w;
  }
}

FlightModel loadExample(const char* relative) {
  const std::unique_ptr<io::Document> doc =
      model::openVehicleFile(lvstab::testing::sourcePath(relative));
  const std::optional<FlightModel> m = readFlight(doc->root().child("flight"));
  doc->throwIfProblems();
  return *m;
}

TEST(FlightLoop, StateSpaceLoopMatchesDirectAlgebraWithSloshEngineBending) {
  const FrozenPlane p = evaluate(loadExample("examples/flight_slosh_engine.yaml").planes[0], 0.0);
  expectLoopMatchesDirectAlgebra(p, {0.05, 0.7, 3.3, 3.76, 12.0, 25.0, 26.15, 80.0});
}

TEST(FlightLoop, StateSpaceLoopMatchesDirectAlgebraForGreensiteWithDriftLoop) {
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  for (double t : {5.0, 50.0, 145.0}) {
    const FrozenPlane p = evaluate(m.planes[0], t);
    ASSERT_NE(p.k_z, 0.0);
    ASSERT_EQ(p.filter.size(), 1u);
    expectLoopMatchesDirectAlgebra(p, {0.01, 0.5, 2.5, 11.0, 17.0, 18.2, 40.0});
  }
}

// Closed-loop stability by eigenvalues (Pade delay) and by the Nyquist count (exact delay)
// on random loops, stable and unstable, open-loop stable and unstable.
TEST(FlightLoop, NyquistCountAgreesWithClosedLoopEigenvaluesOnRandomLoops) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int stable = 0, unstable = 0, open_unstable = 0, compared = 0;
  AnalysisOptions options;
  options.points = 800;
  for (int trial = 0; trial < 60; ++trial) {
    FrozenPlane p;
    p.form = Form::kCoefficients;
    p.velocity_m_s = 200.0 + 800.0 * u(rng);
    p.mu_alpha = -1.0 + 5.0 * u(rng);
    p.mu_c = 1.0 + 9.0 * u(rng);
    p.a1 = -0.02 * u(rng);
    p.a3 = 5.0 + 20.0 * u(rng);
    p.a4 = -(5.0 + 20.0 * u(rng));
    p.gimballed_thrust_n = 1.0e6;
    p.actuator_omega_rad_s = 30.0 + 70.0 * u(rng);
    p.actuator_damping = 0.4 + 0.5 * u(rng);
    p.actuator_delay_s = 0.05 * u(rng);
    p.pade_order = 8;
    p.k_theta = 3.0 * u(rng);
    p.k_theta_dot = 1.2 * u(rng);
    if (u(rng) < 0.5) {
      FrozenMode b;
      b.name = "b";
      b.omega_rad_s = 10.0 + 30.0 * u(rng);
      b.damping = 0.005 + 0.02 * u(rng);
      b.phi_gimbal = 4e-5 * u(rng);
      b.sigma_attitude = b.sigma_rate = 0.3 * (u(rng) - 0.3);
      p.bending.push_back(b);
    }
    if (u(rng) < 0.5) {
      const double w = 10.0 + 20.0 * u(rng);
      p.filter.push_back({0.0, 0.0, w * w, 1.0, 1.4 * w, w * w});
    }
    const LoopAnalysis r = analyze(p, options);
    // Skip loops with a closed-loop pole within 1e-3 of the axis, where the Pade
    // approximation and the exact delay may legitimately differ.
    double margin = 1e9;
    for (const Pole& pole : r.closed_loop_poles) {
      if (pole.omega_rad_s > 1e-9) margin = std::min(margin, std::abs(pole.s.real()));
    }
    if (margin < 1e-3) continue;
    ++compared;
    EXPECT_EQ(r.stable_eigen, r.stable_nyquist) << "trial " << trial << ": " << r.briefReport();
    EXPECT_EQ(r.closed_loop_unstable_eigen, r.nyquist_unstable) << "trial " << trial;
    (r.stable_eigen ? stable : unstable) += 1;
    open_unstable += r.open_loop_unstable > 0 ? 1 : 0;
  }
  EXPECT_GE(compared, 40);
  EXPECT_GE(stable, 5);
  EXPECT_GE(unstable, 5);
  EXPECT_GE(open_unstable, 5);
}

TEST(FlightLoop, FilterSectionsRealizeTheirTransferFunction) {
  const std::vector<FrozenPlane::Section> sections = {{1.0, -8.0, 400.0, 1.0, 20.0, 400.0},
                                                      {0.0, 2.0, 30.0, 0.0, 1.0, 15.0}};
  const StateSpace f = filterStateSpace(sections);
  for (double w : {0.3, 5.0, 20.0, 90.0}) {
    const cd s(0.0, w);
    Eigen::MatrixXcd M = -f.A.cast<cd>();
    M.diagonal().array() += s;
    const cd got = f.D(0, 0) + (f.C.cast<cd>() * M.partialPivLu().solve(f.B.cast<cd>()))(0, 0);
    const cd expected =
        (s * s - 8.0 * s + 400.0) / (s * s + 20.0 * s + 400.0) * (2.0 * s + 30.0) / (s + 15.0);
    EXPECT_TRUE(lvstab::testing::relativelyNear(got, expected, 1e-12));
  }
}

TEST(FlightLoop, OptionsValidateNamesTheOption) {
  AnalysisOptions o;
  o.points = 3;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("points: expected 50..1000000, found 3"),
              std::string::npos);
  }
  ResponseOptions r;
  r.step_s = -1.0;
  EXPECT_THROW(r.validate(), InputError);
}

// Attitude step of a rigid vehicle without aero: theta -> theta_c (type-2 loop).
TEST(FlightResponse, AttitudeStepSettlesOnTheCommand) {
  const FrozenPlane p = evaluate(readText(rigidVehicle("")).planes[0], 0.0);
  ResponseOptions o;
  o.duration_s = 20.0;
  o.step_s = 2e-3;
  const TimeResponse r = simulate(p, ResponseInput::kAttitudeStep, o);
  const Eigen::Index last = r.samples.rows() - 1;
  EXPECT_NEAR(r.samples(last, 1), o.attitude_step_rad, 1e-6 * o.attitude_step_rad);
  EXPECT_NEAR(r.samples(0, 1), 0.0, 1e-15);
  // Without aero the wind has no effect: gust response is zero.
  FrozenPlane q = p;
  q.velocity_m_s = 300.0;
  q.gust_amplitude_m_s = 10.0;
  const TimeResponse g = simulate(q, ResponseInput::kGust, o);
  EXPECT_EQ(g.peak("theta_rad"), 0.0);
  EXPECT_NEAR(g.peak("wind_m_s"), 10.0, 1e-6);
}

TEST(FlightResponse, WindNeedsVelocity) {
  FrozenPlane p = evaluate(readText(rigidVehicle("")).planes[0], 0.0);
  p.velocity_m_s = 0.0;
  EXPECT_THROW((void)simulate(p, ResponseInput::kGust), InputError);
}

}  // namespace
}  // namespace lvstab::flight
