// Tests of the feed-system model and R(s) against closed forms, limiting cases and the
// structure of the equations (never against the program's own output).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/LU>

#include "lvstab/core/numeric.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/propulsion/feed_system.h"
#include "lvstab/propulsion/reader.h"
#include "test_support.h"

namespace lvstab::propulsion {
namespace {

using testing::Tolerance;

::testing::AssertionResult cnear(const Eigen::MatrixXcd& a, const Eigen::MatrixXcd& b, double tol,
                                 Tolerance kind) {
  return testing::matricesNear(a, b, tol, kind);
}

constexpr double kRoundOff = 1e-11;           // relative, for identities of 2x2 products
constexpr double kResonanceTolerance = 1e-6;  // relative, closed-form resonance frequencies

constexpr double kRho = 1140.0;

FeedSystem exampleSystem() {
  const std::unique_ptr<io::Document> doc =
      model::openVehicleFile(testing::testDataPath("propulsion/lox_four_engines.yaml"));
  std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nullptr);
  doc->throwIfProblems();
  return std::move(*feed);
}

// Sample points all over the complex plane (both half-planes, near the axis).
std::vector<Complex> samplePoints() {
  std::mt19937 rng(20141);
  std::uniform_real_distribution<double> re(-300.0, 300.0);
  std::uniform_real_distribution<double> im(-2000.0, 2000.0);
  std::vector<Complex> s = {Complex(0.0, 2.0), Complex(0.0, 700.0), Complex(-5.0, 60.0),
                            Complex(40.0, -900.0)};
  for (int i = 0; i < 12; ++i) s.emplace_back(re(rng), im(rng));
  return s;
}

PumpElement simplePump(double cb, double gain, double rp, double lp) {
  PumpElement p;
  p.node = "pump";
  p.inlet_area = 0.02;
  p.cavitation_compliance = cb;
  p.gain = gain;
  p.resistance = rp;
  p.inertance = lp;
  p.steady_flow = 0.1;
  return p;
}

FeedSystemDescription baseDescription() {
  FeedSystemDescription d;
  d.density = kRho;
  d.engines = 1;
  d.tank = Tank{"tank", 10.0, 8.0, 0.1};
  d.chamber = Chamber{"chamber", 1800.0, 0.05, 1.8, 0.002, 0.0};
  return d;
}

TEST(FeedSystem, ReadsTheIssueExample) {
  const FeedSystem feed = exampleSystem();
  EXPECT_EQ(feed.tankNode(), "lox_tank_bottom");
  EXPECT_EQ(feed.pumpNode(), "lox_pump");
  EXPECT_EQ(feed.chamberNode(), "engine_mount");
  EXPECT_EQ(feed.engines(), 4);
  EXPECT_EQ(feed.pumpIndex(), 4u);
  EXPECT_EQ(feed.parallelPumps(), 4);
  EXPECT_FALSE(feed.isTranscendental());
  EXPECT_FALSE(feed.hasMeasuredElements());
  EXPECT_TRUE(feed.isLumped());
  const auto& line = std::get<LineElement>(feed.feedline()[0]);
  EXPECT_EQ(line.segments, 4);
  const auto& branch = std::get<LineElement>(feed.feedline()[2]);
  EXPECT_EQ(branch.segments, 1);  // default
  EXPECT_EQ(feed.chamber().delay, 0.0);
}

TEST(FeedSystem, PassiveElementsHaveUnitDeterminant) {
  const std::vector<Element> passive = {
      LineElement{12.0, 0.13, 900.0, 1.5e5, 1},
      LineElement{12.0, 0.13, 900.0, 1.5e5, 7},
      DistributedLineElement{5.0, 0.03, 1050.0, 0.0},
      DistributedLineElement{5.0, 0.03, 1050.0, 3.0e6},
      ComplianceElement{2.0e-8},
      AccumulatorElement{5.0e-8, 1.5e4, 8.0e5},
      AccumulatorElement{5.0e-8, 0.0, 0.0},
  };
  for (const Complex s : samplePoints()) {
    for (const Element& e : passive) {
      // det = T11 T22 - T12 T21: round-off is relative to the size of the two products.
      const Matrix2cd t = elementTransferMatrix(e, kRho, s);
      const double scale =
          std::max({1.0, std::abs(t(0, 0) * t(1, 1)), std::abs(t(0, 1) * t(1, 0))});
      EXPECT_LE(std::abs(t.determinant() - 1.0), kRoundOff * scale)
          << elementTypeName(e) << " at s = " << s;
    }
    // Junction: q_out = q_in / N, so det T = 1/N; pump: det T = 1 + m.
    EXPECT_TRUE(testing::relativelyNear(
        elementTransferMatrix(JunctionElement{4}, kRho, s).determinant(), 0.25, kRoundOff));
    const double m = 1.1;
    EXPECT_TRUE(testing::relativelyNear(
        elementTransferMatrix(simplePump(1e-8, m, 2.5e6, 5e4), kRho, s).determinant(), 1.0 + m,
        kRoundOff))
        << "pump at s = " << s;
  }
}

TEST(FeedSystem, ElementMatricesAreTheCatalogueRelations) {
  // Spot-check each relation of DESIGN.md 1.2 written out by hand at one s.
  const Complex s(-3.0, 250.0);
  const double l = 12.0, a = 0.13, c = 900.0, r = 1.5e5;
  const Complex z = r + s * (kRho * l / a);
  const Complex y = s * (a * l / (kRho * c * c));
  Matrix2cd line;
  line << 1.0, -z, -y, 1.0 + y * z;
  EXPECT_TRUE(cnear(elementTransferMatrix(LineElement{l, a, c, r, 1}, kRho, s), line, kRoundOff,
                    Tolerance::kRelative));
  // Lossless distributed line with Gamma = s l / a and Zc = rho a / A.
  const Complex g = s * 5.0 / 1050.0;
  const double zc = kRho * 1050.0 / 0.03;
  Matrix2cd dist;
  dist << std::cosh(g), -zc * std::sinh(g), -std::sinh(g) / zc, std::cosh(g);
  EXPECT_TRUE(cnear(elementTransferMatrix(DistributedLineElement{5.0, 0.03, 1050.0, 0.0}, kRho, s),
                    dist, kRoundOff, Tolerance::kRelative));
  // Accumulator side branch.
  const Complex za = 8.0e5 + s * 1.5e4 + 1.0 / (s * 5.0e-8);
  Matrix2cd acc;
  acc << 1.0, 0.0, -1.0 / za, 1.0;
  EXPECT_TRUE(cnear(elementTransferMatrix(AccumulatorElement{5.0e-8, 1.5e4, 8.0e5}, kRho, s), acc,
                    kRoundOff, Tolerance::kRelative));
  // Pump.
  const Complex zp = 2.5e6 + s * 5e4;
  Matrix2cd pump;
  pump << 1.0 + 1.1 + s * 1e-8 * zp, -zp, -s * 1e-8, 1.0;
  EXPECT_TRUE(cnear(elementTransferMatrix(simplePump(1e-8, 1.1, 2.5e6, 5e4), kRho, s), pump,
                    kRoundOff, Tolerance::kRelative));
}

TEST(FeedSystem, ChainIsTheProductOfItsElements) {
  const FeedSystem feed = exampleSystem();
  for (const Complex s : samplePoints()) {
    Matrix2cd product = Matrix2cd::Identity();
    for (const Element& e : feed.feedline()) {
      product = (elementTransferMatrix(e, feed.density(), s) * product).eval();
    }
    EXPECT_TRUE(cnear(feed.chainTransferMatrix(s), product, kRoundOff, Tolerance::kRelative));
    // A 4-segment line is four quarter-length lines (each with a quarter of R) in series.
    const Matrix2cd quarter =
        elementTransferMatrix(LineElement{3.0, 0.13, 900.0, 1.5e5 / 4.0, 1}, feed.density(), s);
    const Matrix2cd four = quarter * quarter * quarter * quarter;
    EXPECT_TRUE(cnear(feed.elementTransferMatrix(0, s), four, kRoundOff, Tolerance::kRelative));
  }
}

TEST(FeedSystem, ConjugateSymmetry) {
  const FeedSystem feed = exampleSystem();
  for (const Complex s : samplePoints()) {
    const MatrixXcd r = feed.velocityImpedance(s);
    const MatrixXcd rc = feed.velocityImpedance(std::conj(s));
    EXPECT_TRUE(cnear(rc, r.conjugate(), kRoundOff, Tolerance::kRelative)) << s;
    EXPECT_TRUE(r.allFinite());
  }
}

// The seed's eq. 3 solved by hand for a chain of one pump: checks the boundary
// conditions, the force definitions (eqs 4-7) and the N engines of a junction.
TEST(FeedSystem, ForcesOfAMinimalChainByHand) {
  FeedSystemDescription d = baseDescription();
  d.kinematics = Kinematics::kSeed;  // the paper's equations
  d.engines = 3;
  d.feedline = {JunctionElement{3}, simplePump(2e-8, 0.8, 1e6, 2e4)};
  const FeedSystem feed(d);
  const Complex s(-2.0, 180.0);
  const double rho = kRho, h = 10.0, at = 8.0, a1 = 0.1;
  const PumpElement& p = std::get<PumpElement>(d.feedline[1]);
  const Complex zp = p.resistance + s * p.inertance;
  const Complex zc = rho * 1800.0 / (0.05 * (1.0 + 0.002 * s));
  // Unknowns p1, q1 (tank outlet), per column. Pump inlet: p = p1, q = q1 / 3.
  // Pump outlet q_o = q1/3 - s Cb p1 + A_p xp, p_o = (1+m) p1 - Zp q_o; p_o = Zc q_o.
  // => (1+m) p1 = (Zc + Zp) q_o; tank: p1 = s rho h (1 - a1/at) xt - s rho h q1 / at.
  for (int col = 0; col < 2; ++col) {
    const double xt = col == 0 ? 1.0 : 0.0, xp = col == 1 ? 1.0 : 0.0;
    // Linear system in (p1, q1):
    //   (1+m) p1 - (Zc+Zp)(q1/3 - s Cb p1 + A xp) = 0
    //   p1 + s rho h q1 / at = s rho h (1 - a1/at) xt
    Eigen::Matrix2cd a;
    Eigen::Vector2cd b;
    a << (1.0 + p.gain) + (zc + zp) * s * p.cavitation_compliance, -(zc + zp) / 3.0, 1.0,
        s * rho * h / at;
    b << (zc + zp) * p.inlet_area * xp, s * rho * h * (1.0 - a1 / at) * xt;
    const Eigen::Vector2cd x = a.partialPivLu().solve(b);
    const Complex p1 = x(0), q1 = x(1);
    const Complex qo = q1 / 3.0 - s * p.cavitation_compliance * p1 + p.inlet_area * xp;
    const Complex pc = zc * qo;
    Eigen::Matrix<Complex, 4, 1> f;
    f << rho * h * s * (q1 + a1 * xt), a1 * p1,
        3.0 * (-p.inlet_area * p1 - rho * p.steady_flow * (2.0 * (q1 / 3.0) / p.inlet_area + xp)),
        3.0 * 0.05 * 1.8 * pc;
    const MatrixXcd r = feed.velocityImpedance(s);
    EXPECT_TRUE(cnear(r.col(col), f, kRoundOff, Tolerance::kRelative)) << "column " << col;
  }
}

// A pole of R(s) near `guess`: complex secant iteration on 1/(rho h_T s q_1(s)), with
// rho h_T s q_1 = R_00(s) - rho h_T A_1 s (seed eq. 4), which has a simple zero there (q_1
// is the only part of R_00 that resonates). Returns the pole (rad/s).
Complex findPole(const FeedSystem& feed, Complex guess) {
  const double column = feed.density() * feed.tank().liquid_height * feed.tank().outlet_area;
  const auto f = [&](Complex x) { return 1.0 / (feed.velocityImpedance(x)(0, 0) - column * x); };
  Complex x0 = guess * 0.999;
  Complex x1 = guess * 1.001;
  Complex f0 = f(x0);
  Complex f1 = f(x1);
  for (int it = 0; it < 100 && std::abs(x1 - x0) > 1e-14 * std::abs(x1); ++it) {
    const Complex x2 = x1 - f1 * (x1 - x0) / (f1 - f0);
    x0 = x1;
    f0 = f1;
    x1 = x2;
    f1 = f(x1);
  }
  return x1;
}

double peakFrequency(const FeedSystem& feed, double expected_rad_s) {
  return findPole(feed, Complex(0.0, expected_rad_s)).imag();
}

// Classic feed-line resonance: suction-line inertance against the pump's cavitation
// compliance, f = 1 / (2 pi sqrt(L C_b)). The pump outlet is blocked (huge R_p), the line's
// own compliance is negligible (very high wave speed) and is added to C_b exactly as the
// lumped model places it at the pump inlet; L includes the tank column rho h / A_T.
TEST(FeedSystem, InertanceAgainstCavitationComplianceResonance) {
  FeedSystemDescription d = baseDescription();
  d.kinematics = Kinematics::kSeed;  // findPole removes the seed's rho h A_1 s from R_00
  const double l = 10.0, a = 0.01, wave = 1e5, cb = 1e-8;
  d.feedline = {LineElement{l, a, wave, 0.0, 1}, simplePump(cb, 1.1, 1e15, 0.0)};
  const FeedSystem feed(d);
  const double inertance = kRho * l / a + kRho * 10.0 / 8.0;
  const double line_c = a * l / (kRho * wave * wave);
  const double expected_hz = 1.0 / (kTwoPi * std::sqrt(inertance * (cb + line_c)));
  const double found_hz = hzFromRadPerSecond(peakFrequency(feed, 1.02 * kTwoPi * expected_hz));
  EXPECT_NEAR(found_hz / expected_hz, 1.0, kResonanceTolerance)
      << "expected " << expected_hz << " Hz, found " << found_hz << " Hz";
}

// Closed-open distributed line: open at the tank (negligible liquid column), closed at the
// pump (blocked outlet, no cavitation compliance): quarter-wave resonance a / (4 l).
TEST(FeedSystem, ClosedOpenDistributedLineQuarterWave) {
  FeedSystemDescription d = baseDescription();
  d.tank = Tank{"tank", 1e-6, 10.0, 0.01};
  const double l = 10.0, wave = 1000.0;
  d.feedline = {DistributedLineElement{l, 0.01, wave, 0.0}, simplePump(0.0, 0.5, 1e16, 0.0)};
  const FeedSystem feed(d);
  EXPECT_TRUE(feed.isTranscendental());
  const double expected_hz = wave / (4.0 * l);
  const double found_hz = hzFromRadPerSecond(peakFrequency(feed, 1.02 * kTwoPi * expected_hz));
  EXPECT_NEAR(found_hz / expected_hz, 1.0, kResonanceTolerance);
  // And the third harmonic 3 a / (4 l).
  const double third_hz = hzFromRadPerSecond(peakFrequency(feed, 3.05 * kTwoPi * expected_hz));
  EXPECT_NEAR(third_hz / (3.0 * expected_hz), 1.0, kResonanceTolerance);
}

// A lumped line of n L-sections (series inertance, then compliance) converges to the
// distributed line. The L-section is a first-order (Lie) splitting of exp(l G): it equals
// the second-order symmetric splitting up to a shift of half a segment's compliance from
// one end to the other, so the error is O(1/n): observed order 1.
// Scale-free error of the lumped line's transfer matrix against the distributed line's at
// 15 Hz, for each segment count (entries relative to their own scale: Zc for T12).
std::vector<double> transferErrors(LineSection section, std::initializer_list<int> counts) {
  const double l = 12.0, a = 0.13, wave = 900.0, r = 1.5e5;
  const Complex s(0.0, kTwoPi * 15.0);
  const Matrix2cd exact = elementTransferMatrix(DistributedLineElement{l, a, wave, r}, kRho, s);
  std::vector<double> errors;
  for (int n : counts) {
    const Matrix2cd lumped = elementTransferMatrix(LineElement{l, a, wave, r, n, section}, kRho, s);
    const double zc = kRho * wave / a;
    Matrix2cd diff = lumped - exact;
    diff(0, 1) /= zc;
    diff(1, 0) *= zc;
    errors.push_back(diff.cwiseAbs().maxCoeff());
  }
  return errors;
}

TEST(FeedSystem, SegmentedLineConvergesToDistributedLineAtFirstOrder) {
  const double l = 12.0, wave = 900.0;
  const std::vector<double> errors = transferErrors(LineSection::kL, {16, 32, 64, 128, 256});
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    const double order = std::log2(errors[i] / errors[i + 1]);
    EXPECT_NEAR(order, 1.0, 0.05) << "n = " << (16 << i) << " error " << errors[i];
  }
  EXPECT_LT(errors.back(), 0.02);
  // The resonance of the closed-open configuration converges at the same rate.
  FeedSystemDescription d = baseDescription();
  d.tank = Tank{"tank", 1e-6, 10.0, 0.01};
  const double quarter_hz = wave / (4.0 * l);
  std::vector<double> freq_errors;
  for (int n : {8, 16, 32, 64}) {
    d.feedline = {LineElement{l, 0.01, wave, 0.0, n}, simplePump(0.0, 0.5, 1e16, 0.0)};
    const FeedSystem feed(d);
    const double f = hzFromRadPerSecond(peakFrequency(feed, kTwoPi * quarter_hz));
    freq_errors.push_back(std::abs(f - quarter_hz) / quarter_hz);
  }
  for (std::size_t i = 0; i + 1 < freq_errors.size(); ++i) {
    EXPECT_NEAR(std::log2(freq_errors[i] / freq_errors[i + 1]), 1.0, 0.1) << "n = " << (8 << i);
  }
}

// section: pi (C/2, Z, C/2 per segment) is symmetric, so the end effect of the L-section
// (0.5/n) is gone: second order in 1/n.
TEST(FeedSystem, PiSectionLineConvergesToDistributedLineAtSecondOrder) {
  const std::vector<double> errors = transferErrors(LineSection::kPi, {8, 16, 32, 64});
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    EXPECT_NEAR(std::log2(errors[i] / errors[i + 1]), 2.0, 0.05) << "n = " << (8 << i);
  }
}

// A pi-section line of n segments is, element by element, a compliance C/2 (C = A (l/n) /
// (rho a^2)), n - 1 L-sections and one L-section whose compliance is C/2 (wave speed a sqrt 2,
// the same inertance): R(s) of the two chains, on a moving duct, everywhere in the plane.
TEST(FeedSystem, PiSectionLineIsHalfCompliancesAroundLSections) {
  const double l = 9.0, area = 0.08, wave = 1000.0, r = 3e5;
  const int n = 5;
  FeedSystemDescription pi = baseDescription();
  pi.engines = 2;
  pi.feedline = {LineElement{l, area, wave, r, n, LineSection::kPi},
                 simplePump(1e-8, 1.1, 1e6, 2e4), JunctionElement{2},
                 LineElement{2.0, 0.02, 1100.0, 1e6, 2, LineSection::kPi}};
  FeedSystemDescription explicit_chain = pi;
  const double c_half = 0.5 * area * (l / n) / (kRho * wave * wave);
  const double c_half_branch = 0.5 * 0.02 * (2.0 / 2) / (kRho * 1100.0 * 1100.0);
  explicit_chain.feedline = {ComplianceElement{c_half},
                             LineElement{l * (n - 1) / n, area, wave, r * (n - 1) / n, n - 1},
                             LineElement{l / n, area, wave * std::sqrt(2.0), r / n, 1},
                             simplePump(1e-8, 1.1, 1e6, 2e4),
                             JunctionElement{2},
                             ComplianceElement{c_half_branch},
                             LineElement{1.0, 0.02, 1100.0, 5e5, 1},
                             LineElement{1.0, 0.02, 1100.0 * std::sqrt(2.0), 5e5, 1}};
  const FeedSystem a(pi);
  const FeedSystem b(explicit_chain);
  for (const Complex& z : samplePoints()) {
    EXPECT_TRUE(
        cnear(a.velocityImpedance(z), b.velocityImpedance(z), kRoundOff, Tolerance::kRelative))
        << z;
  }
}

// lim_{s->inf} R(s)/s: the analytic leading-order value against Richardson extrapolation
// of R(s)/s on the positive real axis (R(s)/s = M + D/s + O(1/s^2)).
TEST(FeedSystem, AsymptoticAddedMassMatchesTheLimit) {
  std::vector<FeedSystem> systems = {exampleSystem()};
  {
    FeedSystemDescription d = baseDescription();
    d.engines = 2;
    // Unusual order: compliance at the tank outlet, pump before the junction, an
    // inductive accumulator, pump without cavitation compliance.
    d.feedline = {ComplianceElement{1e-8},
                  LineElement{4.0, 0.05, 1000.0, 1e5, 2},
                  simplePump(0.0, 0.7, 1e6, 3e4),
                  AccumulatorElement{2e-8, 1e4, 1e5},
                  JunctionElement{2},
                  LineElement{2.0, 0.02, 1100.0, 1e6, 1}};
    systems.emplace_back(d);
    d.feedline = {simplePump(1e-8, 1.0, 1e6, 0.0), JunctionElement{2},
                  LineElement{2.0, 0.02, 1100.0, 1e6, 3}};
    systems.emplace_back(d);
  }
  for (const FeedSystem& feed : systems) {
    const MatrixXd m = feed.asymptoticAddedMass();
    const double sigma = 2e5;
    const MatrixXcd r1 = feed.velocityImpedance(Complex(sigma, 0.0)) / sigma;
    const MatrixXcd r2 = feed.velocityImpedance(Complex(2.0 * sigma, 0.0)) / (2.0 * sigma);
    const MatrixXcd extrapolated = 2.0 * r2 - r1;
    EXPECT_TRUE(cnear(Eigen::MatrixXcd(extrapolated), Eigen::MatrixXcd(m.cast<Complex>()), 1e-5,
                      Tolerance::kRelative));
    EXPECT_EQ(m.row(3).norm(), 0.0);
  }
}

// With a distributed line the limit is taken along the positive real axis.
TEST(FeedSystem, AsymptoticAddedMassWithDistributedLineAndDelay) {
  FeedSystemDescription d = baseDescription();
  d.chamber.delay = 0.001;
  d.feedline = {DistributedLineElement{6.0, 0.05, 1000.0, 0.0}, simplePump(1e-8, 1.0, 1e6, 2e4),
                LineElement{2.0, 0.02, 1100.0, 1e6, 1}};
  const FeedSystem feed(d);
  const MatrixXd m = feed.asymptoticAddedMass();
  // Zin -> Zc of the line: R(s)/s = M + O(Zc / (s rho h / A_T)); take s far out.
  const double sigma = 1e8;
  const MatrixXcd r1 = feed.velocityImpedance(Complex(sigma, 0.0)) / sigma;
  const MatrixXcd r2 = feed.velocityImpedance(Complex(2.0 * sigma, 0.0)) / (2.0 * sigma);
  EXPECT_TRUE(cnear(Eigen::MatrixXcd(2.0 * r2 - r1), Eigen::MatrixXcd(m.cast<Complex>()), 1e-5,
                    Tolerance::kRelative));
  // The tank sees the liquid column only: q1 -> (A_T - A_1) xdot_T, F1/s -> rho h A_T.
  EXPECT_NEAR(m(0, 0), kRho * 10.0 * 8.0, 1e-9 * kRho * 10.0 * 8.0);
}

TEST(FeedSystem, ConstructorRejectsInvalidDescriptions) {
  FeedSystemDescription d = baseDescription();
  d.feedline = {LineElement{1.0, 0.01, 1000.0, 0.0, 1}};
  EXPECT_THROW(FeedSystem{d}, InputError);  // no pump
  d.feedline.push_back(simplePump(1e-8, 1.0, 0.0, 0.0));
  d.engines = 2;
  EXPECT_THROW(FeedSystem{d}, InputError);  // 2 engines, no junction
  d.engines = 1;
  d.feedline[0] = LineElement{1.0, -0.01, 1000.0, 0.0, 1};
  try {
    const FeedSystem f(d);
    FAIL() << "negative area accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("propulsion.feedline[0] (line).area"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lvstab::propulsion
