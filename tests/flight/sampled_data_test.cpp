// Sampled-data autopilot against independent routes: the ZOH double integrator and its PD
// closed loop in closed form (Franklin-Powell), the discrete loop's frequency response against
// a second assembly (eigendecomposition instead of the matrix exponential, the filter and the
// delay as separate factors), and the continuous limit T -> 0.
#include <array>
#include <cmath>
#include <complex>
#include <iostream>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "flight/sampled_data_internal.h"
#include "flight_test_support.h"
#include "lvstab/flight/loop_analysis.h"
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

TEST(SampledData, ZohOfTheDoubleIntegratorAndItsPdLoopMatchTheClosedForm) {
  // theta'' = u: Phi = [[1, T], [0, 1]], Gamma = [T^2/2, T]; with the input delayed by f:
  // Gamma0 = [(T-f)^2/2, T-f], Gamma1 = [f^2/2 + (T-f) f, f] (Franklin-Powell 4.3.4).
  Eigen::MatrixXd A(2, 2);
  A << 0, 1, 0, 0;
  const Eigen::VectorXd B = Eigen::Vector2d(0, 1);
  const double T = 0.1, f = 0.03, tol = 1e-14;
  const ZohEquivalent z = zohEquivalent(A, B, T, 0.0);
  EXPECT_NEAR(z.phi(0, 1), T, tol);
  EXPECT_NEAR(z.phi(0, 0), 1.0, tol);
  EXPECT_NEAR(z.gamma0(0), T * T / 2, tol);
  EXPECT_NEAR(z.gamma0(1), T, tol);
  const ZohEquivalent zf = zohEquivalent(A, B, T, f);
  EXPECT_NEAR(zf.gamma0(0), (T - f) * (T - f) / 2, tol);
  EXPECT_NEAR(zf.gamma0(1), T - f, tol);
  EXPECT_NEAR(zf.gamma1(0), f * f / 2 + (T - f) * f, tol);
  EXPECT_NEAR(zf.gamma1(1), f, tol);
  // PD u = -(Kp theta + Kd theta'): z^2 + (Kp T^2/2 + Kd T - 2) z + (Kp T^2/2 - Kd T + 1).
  const double kp = 4.0, kd = 3.0;
  const Eigen::RowVector2d K(kp, kd);
  const Eigen::MatrixXd Acl = z.phi - z.gamma0 * K;
  const Eigen::VectorXcd eig = Acl.eigenvalues();
  const double p1 = kp * T * T / 2 + kd * T - 2, p0 = kp * T * T / 2 - kd * T + 1;
  for (Eigen::Index i = 0; i < 2; ++i) {
    EXPECT_NEAR(std::abs(eig(i) * eig(i) + p1 * eig(i) + p0), 0.0, 1e-13);
  }
}

/// L(e^{j w T}) by a second route: Phi and Gamma from the eigendecomposition of the plant
/// (no matrix exponential), the plant, the z^-q delay and each filter section multiplied.
cd secondRoute(const FrozenPlane& plane, const DiscreteLoop& d, double w) {
  const SecondOrderEquations eq = buildEquations(plane);
  FrozenPlane bare = plane;
  bare.filter.clear();
  const StateSpace p = loopStateSpace(bare, eq, 0);
  const double T = d.sample_time_s, f = d.fractional_delay_s;
  const Eigen::EigenSolver<Eigen::MatrixXd> es(p.A);
  const Eigen::MatrixXcd V = es.eigenvectors();
  const Eigen::VectorXcd lam = es.eigenvalues();
  const Eigen::PartialPivLU<Eigen::MatrixXcd> lu(V);
  const Eigen::VectorXcd vb = lu.solve(p.B.col(0).cast<cd>());
  auto integral = [](cd l, double h) {  // int_0^h e^{l s} ds
    return std::abs(l * h) < 1e-8 ? h * (1.0 + 0.5 * l * h) : (std::exp(l * h) - 1.0) / l;
  };
  const cd z = std::exp(cd(0.0, w * T));
  // C (zI - Phi)^{-1} (Gamma0 + Gamma1 / z) in the eigenbasis (diagonal).
  const Eigen::RowVectorXcd cv = p.C.row(0).cast<cd>() * V;
  cd g = 0.0;
  for (Eigen::Index i = 0; i < lam.size(); ++i) {
    const cd g0 = integral(lam(i), T - f);
    const cd g1 = std::exp(lam(i) * (T - f)) * integral(lam(i), f);
    g += cv(i) * vb(i) * (g0 + g1 / z) / (z - std::exp(lam(i) * T));
  }
  cd h = 1.0;
  for (const FrozenPlane::Section& s : plane.filter) {
    h *= digitalSectionResponse(tustinSection(s, T, prewarpFrequency(s, T)), z);
  }
  for (const DigitalSection& s : plane.digital_filter) h *= digitalSectionResponse(s, z);
  return -h * std::pow(z, -d.delay_samples) * g;
}

TEST(SampledData, FrequencyResponseMatchesASecondRouteGreensite70s) {
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  for (double T : {0.02, 0.01, 0.015}) {  // 0.015: the 0.02 s actuator delay is fractional
    FrozenPlane plane = evaluate(m.planes[0], 70.0);
    plane.sample_time_s = T;
    plane.computation_delay_samples = 1;
    const DiscreteLoop d = discretizeLoop(plane, buildEquations(plane));
    const LoopAnalysis r = analyze(plane);
    double worst = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < r.frequency_response.size(); i += 7) {
      const FrequencyPoint& fp = r.frequency_response[i];
      const cd ref = secondRoute(plane, d, fp.omega_rad_s);
      worst = std::max(worst, std::abs(fp.L - ref) / std::max(1.0, std::abs(ref)));
      scale = std::max(scale, std::abs(ref));
    }
    std::cout << "T = " << T << " s: max |L - L_ref| / max(1, |L_ref|) = " << worst << "\n";
    EXPECT_LT(worst, 1e-9) << T;
    // The hybrid closed loop: discrete eigenvalues and the discrete Nyquist count agree.
    EXPECT_EQ(r.status, AnalysisStatus::kOk) << T;
    EXPECT_EQ(r.stable_eigen, r.closed_loop_spectral_radius < 1.0);
  }
}

/// The margins compared in the T -> 0 limit, in their units (dB, deg, 1).
struct MarginSet {
  double rigid_gm_db, rigid_lower_gm_db, rigid_pm_deg, crossover_rad_s, nyquist_distance,
      disk_margin;
};

MarginSet marginSet(const LoopAnalysis& r) {
  double crossover = 0.0;
  for (const Crossing& c : r.crossings) {
    if (c.kind == MarginKind::kRigidPhase) {
      crossover = c.omega_rad_s;
      break;
    }
  }
  return {r.rigid_gain_margin_db.value_or(0.0),
          r.rigid_lower_gain_margin_db.value_or(0.0),
          r.rigid_phase_margin_deg.value_or(0.0),
          crossover,
          r.nyquist_distance,
          r.disk_margin};
}

/// The largest difference of two margin sets, each relative to max(1, |reference|).
double largestRelativeDifference(const MarginSet& a, const MarginSet& ref) {
  const std::array<double, 6> x{a.rigid_gm_db,     a.rigid_lower_gm_db, a.rigid_pm_deg,
                                a.crossover_rad_s, a.nyquist_distance,  a.disk_margin};
  const std::array<double, 6> y{ref.rigid_gm_db,     ref.rigid_lower_gm_db, ref.rigid_pm_deg,
                                ref.crossover_rad_s, ref.nyquist_distance,  ref.disk_margin};
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst = std::max(worst, std::abs(x[i] - y[i]) / std::max(1.0, std::abs(y[i])));
  }
  return worst;
}

TEST(SampledData, MarginsConvergeToTheContinuousOnesAsTheSampleTimeGoesToZero) {
  // Greensite at 70 s, no computation delay. The sampled loop is, to first order in T, the
  // continuous loop with the hold's half-sample delay e^{-s T/2} (ZOH = e^{-sT/2} sinc, the
  // aliases O(T^3) for this relative-degree-2 plant, Tustin with prewarping O(T^2)):
  //  (a) against the continuous loop the margins differ by O(T): the phase margin by
  //      -omega_c T/2 rad (closed form), every margin's difference / T bounded;
  //  (b) against the continuous loop with tau + T/2 the difference is O(T^2), below 1e-6
  //      (relative to max(1, |margin|)) at T = 1e-6 s.
  const FlightModel m = loadExample("examples/greensite_lv.yaml");
  const FrozenPlane continuous = evaluate(m.planes[0], 70.0);
  const LoopAnalysis rc = analyze(continuous);
  ASSERT_TRUE(rc.closed_loop_stable);
  const MarginSet c = marginSet(rc);
  ASSERT_GT(c.crossover_rad_s, 0.0);
  std::cout << "T (s)     |dGM| (dB)   |dPM| (deg)  dPM/(-w_c T/2) |d NyqDist|  |d disk|   "
               "vs tau+T/2\n";
  double previous = std::numeric_limits<double>::infinity();
  for (double T : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    FrozenPlane plane = continuous;
    plane.sample_time_s = T;
    const LoopAnalysis rs = analyze(plane);
    ASSERT_EQ(rs.status, AnalysisStatus::kOk) << T;
    EXPECT_TRUE(rs.closed_loop_stable) << T;
    EXPECT_LT(rs.closed_loop_spectral_radius, 1.0) << T;
    // q = 0.02 s / T whole samples: registers in the state up to kMaxDelayRegisters, the
    // Pade form beyond (T <= 1e-4 s here), the discrete Nyquist count agreeing either way.
    EXPECT_EQ(rs.delay_samples, static_cast<int>(std::lround(continuous.actuator_delay_s / T)));
    EXPECT_EQ(rs.closed_loop_delay_as_pade, rs.delay_samples > kMaxDelayRegisters) << T;
    EXPECT_EQ(rs.stable_eigen, rs.stable_nyquist) << T;
    const MarginSet s = marginSet(rs);
    FrozenPlane half = continuous;
    half.actuator_delay_s += 0.5 * T;
    const double second_order = largestRelativeDifference(s, marginSet(analyze(half)));
    const double first_order = largestRelativeDifference(s, c);
    // (a) the closed form of the phase-margin slope: dPM = -omega_c T/2 (rad), to O(T).
    const double pm_slope_ratio = (s.rigid_pm_deg - c.rigid_pm_deg) /
                                  (-0.5 * c.crossover_rad_s * T * 180.0 / std::numbers::pi);
    std::cout << fmt::format("{:8.0e}  {:11.3e}  {:11.3e}  {:13.8f}  {:11.3e}  {:9.3e}  {:9.3e}\n",
                             T, std::abs(s.rigid_gm_db - c.rigid_gm_db),
                             std::abs(s.rigid_pm_deg - c.rigid_pm_deg), pm_slope_ratio,
                             std::abs(s.nyquist_distance - c.nyquist_distance),
                             std::abs(s.disk_margin - c.disk_margin), second_order);
    // The slope's own O(T) remainder is 2 omega_c T; below T = 1e-5 s the rounding floor
    // (next) dominates the 1e-4 deg difference, so the slope is checked down to 1e-5 s.
    constexpr double kSlopeRemainderPerOmegaT = 3.0;
    constexpr double kSlopeFloor = 2e-4;
    if (T >= 1e-5) {
      EXPECT_NEAR(pm_slope_ratio, 1.0,
                  kSlopeRemainderPerOmegaT * c.crossover_rad_s * T + kSlopeFloor)
          << T;
    }
    constexpr double kFirstOrderBoundPerSecond = 10.0;  // |difference| / T, relative
    EXPECT_LT(first_order, kFirstOrderBoundPerSecond * T) << T;
    EXPECT_LT(first_order, previous) << T;  // the trend: monotone towards the continuous
    previous = first_order;
    // O(T^2) with a rounding floor: the Tustin sections' z^-1 coefficients are ~ (2/T)^2
    // times the s-domain ones, their sum at z = 1 cancels to 1e-16 (2/T)^2 / a0 relative.
    constexpr double kSecondOrderBoundPerSecond2 = 30.0;
    constexpr double kRoundingFloor = 5e-7;
    EXPECT_LT(second_order, kSecondOrderBoundPerSecond2 * T * T + kRoundingFloor) << T;
    if (T == 1e-6) {
      EXPECT_LT(second_order, 1e-6);
    }
  }
  EXPECT_LT(previous, 1e-5);  // at T = 1e-6 s the raw difference is of the order of T
}

TEST(SampledData, AZDomainFilterEqualToTheTustinConversionGivesTheSameLoop) {
  // The bending filter given as the z sections that Tustin with prewarping makes of it
  // (digital_filter) instead of the s sections (filter): the same discrete loop.
  const FlightModel m = loadExample("examples/greensite_lv_digital.yaml");
  const FrozenPlane s_form = evaluate(m.planes[0], 70.0);
  ASSERT_FALSE(s_form.filter.empty());
  FrozenPlane z_form = s_form;
  z_form.filter.clear();
  for (const FrozenPlane::Section& sec : s_form.filter) {
    const double T = s_form.sample_time_s;
    z_form.digital_filter.push_back(tustinSection(sec, T, prewarpFrequency(sec, T)));
  }
  const LoopAnalysis a = analyze(s_form);
  const LoopAnalysis b = analyze(z_form);
  ASSERT_EQ(a.frequency_response.size(), b.frequency_response.size());
  for (std::size_t i = 0; i < a.frequency_response.size(); ++i) {
    const cd La = a.frequency_response[i].L;
    EXPECT_LE(std::abs(La - b.frequency_response[i].L), 1e-12 * std::max(1.0, std::abs(La)));
  }
  ASSERT_TRUE(a.rigid_phase_margin_deg && b.rigid_phase_margin_deg);
  EXPECT_NEAR(*a.rigid_phase_margin_deg, *b.rigid_phase_margin_deg, 1e-9);
  EXPECT_NEAR(a.closed_loop_spectral_radius, b.closed_loop_spectral_radius, 1e-12);
}

TEST(SampledData, PrewarpingMapsTheSectionFrequencyExactly) {
  // At the prewarp frequency w_p, H_d(e^{j w_p T}) = H(j w_p); plain Tustin (w_p T >= pi)
  // maps s = j (2/T) tan(w T/2) instead.
  const FrozenPlane::Section notch{1.0, -2.0 * 0.2 * 150.0, 150.0 * 150.0,
                                   1.0, 2.0 * 0.5 * 150.0,  150.0 * 150.0};
  const double T = 0.01;
  const double wp = prewarpFrequency(notch, T);
  EXPECT_DOUBLE_EQ(wp, 150.0);
  const DigitalSection d = tustinSection(notch, T, wp);
  const cd hs = (cd(0.0, wp) * cd(0.0, wp) + notch.b1 * cd(0.0, wp) + notch.b0) /
                (cd(0.0, wp) * cd(0.0, wp) + notch.a1 * cd(0.0, wp) + notch.a0);
  const cd hz = digitalSectionResponse(d, std::exp(cd(0.0, wp * T)));
  EXPECT_LT(std::abs(hz - hs), 1e-12 * std::abs(hs));
  const FrozenPlane::Section high{1.0, 0.0, 400.0 * 400.0, 1.0, 400.0, 400.0 * 400.0};
  EXPECT_EQ(prewarpFrequency(high, T), 0.0);  // 400 rad/s > pi/T = 314 rad/s
}

}  // namespace
}  // namespace lvstab::flight
