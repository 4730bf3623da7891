// Honest lumping: a lumped line's own modes against the distributed line's closed form
// f_k = (2k - 1) a / (4 l), the lumped modes checked against a second algorithm (the
// eigenvalues of the L-section network written in the time domain), and segments: auto.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Eigenvalues>

#include "lvstab/core/numeric.h"
#include "lvstab/propulsion/lumping.h"

namespace lvstab::propulsion {
namespace {

constexpr double kRho = 1140.0;
constexpr double kAgreement = 1e-7;  // relative: root bracketing against a dense eigen-solve
const LineElement kSuction{12.0, 0.13, 900.0, 1.5e5, 4};  // the default example's suction line

// Natural frequencies (rad/s) of n lossless L-sections (series L, then shunt C) between a
// constant-pressure end and a closed end, from the eigenvalues of the network
// L q_i' = p_{i-1} - p_i, C p_i' = q_i - q_{i+1}: inlet open (p_0 = 0) and outlet closed
// (q_{n+1} = 0) when `inlet_open`, else inlet closed (q_1 = 0: the first inertance carries
// nothing) and outlet open (p_n = 0).
std::vector<double> networkModes(const LineElement& line, int n, bool inlet_open) {
  const double l = kRho * (line.length / n) / line.area;
  const double c = line.area * (line.length / n) / (kRho * line.wave_speed * line.wave_speed);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 2 * n);  // [q_1..q_n, p_1..p_n]
  // In the scaled states sqrt(L) q and sqrt(C) p every entry is +-1/sqrt(LC) (balanced).
  const double k = 1.0 / std::sqrt(l * c);
  for (int i = 0; i < n; ++i) {
    if (i > 0) a(i, n + i - 1) = k;  // p_{i-1}
    a(i, n + i) = -k;                // p_i
    a(n + i, i) = k;                 // q_i
    if (i + 1 < n) a(n + i, i + 1) = -k;
  }
  if (!inlet_open) {  // q_1 = 0 and p_n = 0: remove those states
    std::vector<int> keep;
    for (int v = 1; v < 2 * n - 1; ++v) keep.push_back(v);
    Eigen::MatrixXd b(keep.size(), keep.size());
    for (std::size_t i = 0; i < keep.size(); ++i)
      for (std::size_t j = 0; j < keep.size(); ++j) b(i, j) = a(keep[i], keep[j]);
    a = b;
  }
  const Eigen::EigenSolver<Eigen::MatrixXd> solver(a, false);
  std::vector<double> w;
  for (Eigen::Index i = 0; i < solver.eigenvalues().size(); ++i) {
    if (solver.eigenvalues()(i).imag() > 1e-6) w.push_back(solver.eigenvalues()(i).imag());
  }
  std::sort(w.begin(), w.end());
  return w;
}

double worstByNetwork(const LineElement& line, int n, double fmax_hz) {
  const double quarter = line.wave_speed / (4.0 * line.length);
  double worst = 0.0;
  for (bool inlet_open : {true, false}) {
    const std::vector<double> w = networkModes(line, n, inlet_open);
    for (int k = 0; (2 * k + 1) * quarter <= fmax_hz; ++k) {
      const double exact = kTwoPi * (2 * k + 1) * quarter;
      worst = std::max(worst, k < static_cast<int>(w.size()) ? std::abs(w[k] / exact - 1.0) : 1.0);
    }
  }
  return worst;
}

TEST(Lumping, OwnModesAgreeWithTheNetworkEigenvalues) {
  for (int n : {2, 4, 7, 16, 52}) {
    int modes = 0;
    const double got = lumpedModeDifference(kSuction, n, kRho, 60.0, &modes);
    EXPECT_EQ(modes, 2);  // 18.75 and 56.25 Hz below 60 Hz
    EXPECT_NEAR(got, worstByNetwork(kSuction, n, 60.0), kAgreement) << n;
  }
}

TEST(Lumping, FourSegmentsOfTheDefaultExampleAreTooFew) {
  const double d = lumpedModeDifference(kSuction, 4, kRho, 60.0);
  EXPECT_GT(d, kLumpingTolerance);
  // No mode in the band: nothing to check.
  EXPECT_EQ(lumpedModeDifference(kSuction, 1, kRho, 10.0), 0.0);
}

// segments: auto is the smallest count whose own modes meet 1 % (against the closed form
// through the independent network eigenvalues), and it grows with the band.
TEST(Lumping, AutoSegmentsIsTheSmallestCountMeetingTheTolerance) {
  for (double fmax : {30.0, 60.0, 120.0}) {
    const int n = requiredSegments(kSuction, kRho, fmax);
    EXPECT_LE(worstByNetwork(kSuction, n, fmax), kLumpingTolerance) << fmax;
    EXPECT_GT(worstByNetwork(kSuction, n - 1, fmax), kLumpingTolerance) << fmax;
  }
  EXPECT_LT(requiredSegments(kSuction, kRho, 30.0), requiredSegments(kSuction, kRho, 120.0));
}

TEST(Lumping, FeedSystemResolvesAutoSegments) {
  FeedSystemDescription d;
  d.density = kRho;
  d.tank = Tank{"tank", 10.0, 8.0, 0.13};
  d.chamber = Chamber{"chamber", 1800.0, 0.05, 1.8, 0.002, 0.0};
  PumpElement p;
  p.node = "pump";
  p.inlet_area = 0.03;
  p.gain = 1.0;
  p.resistance = 1e6;
  LineElement automatic = kSuction;
  automatic.segments = 0;
  d.feedline = {automatic, p};
  d.auto_segments_fmax_hz = 60.0;
  const FeedSystem feed(d);
  const int n = std::get<LineElement>(feed.feedline()[0]).segments;
  EXPECT_EQ(n, requiredSegments(kSuction, kRho, 60.0));
  const std::vector<LumpingCheck> checks = checkLumping(feed, 60.0);
  ASSERT_EQ(checks.size(), 1u);
  EXPECT_TRUE(checks[0].ok());
  EXPECT_NEAR(checks[0].segments_per_wavelength, n * 900.0 / (12.0 * 60.0), 1e-12);
}

// A pi-section chain (C/2, L, C/2 per segment) is symmetric: T11 = T22 = cos(n theta) with
// cos theta = 1 - omega^2 L C / 2, so its own modes have the closed form
// omega_k = 2 / sqrt(L C) sin((2k - 1) pi / (4 n)), k = 1..n, both ways round.
double piWorstByClosedForm(const LineElement& line, int n, double fmax_hz) {
  const double l = kRho * (line.length / n) / line.area;
  const double c = line.area * (line.length / n) / (kRho * line.wave_speed * line.wave_speed);
  const double quarter = line.wave_speed / (4.0 * line.length);
  double worst = 0.0;
  for (int k = 1; (2 * k - 1) * quarter <= fmax_hz; ++k) {
    if (k > n) return 1.0;  // n segments between an open and a closed end have n modes
    const double lumped =
        2.0 / std::sqrt(l * c) * std::sin((2 * k - 1) * std::numbers::pi / (4.0 * n));
    worst = std::max(worst, std::abs(lumped / (kTwoPi * (2 * k - 1) * quarter) - 1.0));
  }
  return worst;
}

LineElement piSuction() {
  LineElement line = kSuction;
  line.section = LineSection::kPi;
  return line;
}

TEST(Lumping, PiSectionModesHaveTheClosedForm) {
  for (int n : {1, 2, 4, 7, 10, 52}) {
    EXPECT_NEAR(lumpedModeDifference(piSuction(), n, kRho, 60.0),
                piWorstByClosedForm(piSuction(), n, 60.0), kAgreement)
        << n;
  }
}

// Doubling the segments divides the worst mode difference by about 4 for pi-sections (second
// order) and by about 2 for L-sections (first order).
TEST(Lumping, PiSectionsConvergeAtSecondOrderLSectionsAtFirst) {
  constexpr double kOrderSlack = 0.15;  // of the ratio, at 16 -> 32 segments
  const double pi_ratio = lumpedModeDifference(piSuction(), 16, kRho, 60.0) /
                          lumpedModeDifference(piSuction(), 32, kRho, 60.0);
  const double l_ratio = lumpedModeDifference(kSuction, 16, kRho, 60.0) /
                         lumpedModeDifference(kSuction, 32, kRho, 60.0);
  EXPECT_NEAR(pi_ratio, 4.0, 4.0 * kOrderSlack);
  EXPECT_NEAR(l_ratio, 2.0, 2.0 * kOrderSlack);
}

TEST(Lumping, AutoPiSegmentsAreTheSmallestCountByTheClosedForm) {
  for (double fmax : {30.0, 60.0, 120.0}) {
    const int n = requiredSegments(piSuction(), kRho, fmax);
    EXPECT_LE(piWorstByClosedForm(piSuction(), n, fmax), kLumpingTolerance) << fmax;
    EXPECT_GT(piWorstByClosedForm(piSuction(), n - 1, fmax), kLumpingTolerance) << fmax;
    EXPECT_LT(n, requiredSegments(kSuction, kRho, fmax)) << fmax;
  }
}

}  // namespace
}  // namespace lvstab::propulsion
