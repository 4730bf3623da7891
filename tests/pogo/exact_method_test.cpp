// lvstab pogo — exact refinement, completeness count and the direct method.
#include "lvstab/pogo/exact_method.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "lvstab/pogo/direct_method.h"
#include "lvstab/pogo/fast_method.h"
#include "pogo/exact_internal.h"
#include "pogo/fast_internal.h"
#include "test_problems.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

using lvstab::testing::relativelyNear;

constexpr double kRootTolerance = 1e-10;      // closed-form polynomial roots
constexpr double kResidualTolerance = 1e-10;  // sigma_min / sigma_max of T at a root
constexpr double kFastVsExact = 1e-2;         // the 1 % criterion

Complex nearest(const std::vector<Complex>& set, Complex z) {
  return *std::min_element(set.begin(), set.end(),
                           [z](Complex a, Complex b) { return std::abs(a - z) < std::abs(b - z); });
}

std::vector<Complex> values(const std::vector<Root>& roots, RootKind kind) {
  std::vector<Complex> out;
  for (const Root& r : roots)
    if (r.kind == kind) out.push_back(r.s);
  return out;
}

Band band30() {
  Band b;
  b.fmin_hz = 1.0;
  b.fmax_hz = 30.0;
  return b;
}

TEST(ExactMethod, OneModeLineRootsAndCount) {
  const testing::OneModeLine line;
  const CoupledProblem problem = line.problem();
  const Band band = band30();
  const FastResult fast = solveFast(problem, band, FastOptions{});
  const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
  const std::vector<Complex> in_band = values(exact.roots, RootKind::kBand);
  ASSERT_EQ(in_band.size(), 2u);
  for (const Complex& z : line.exactRoots()) {
    if (z.imag() <= 0.0) continue;
    EXPECT_TRUE(relativelyNear(nearest(in_band, z), z, kRootTolerance));
  }
  for (const Root& r : exact.roots) {
    if (r.kind == RootKind::kBand) {
      EXPECT_LE(r.residual, kResidualTolerance);
    }
  }
  EXPECT_EQ(exact.completeness.status, CompletenessStatus::kComplete) << exact.completeness.message;
  EXPECT_EQ(exact.completeness.poles_inside, 1);  // the feed-line mode, a pole of R
  EXPECT_EQ(exact.completeness.count, 2);
  EXPECT_EQ(exact.completeness.winding, 1);  // Z - P
}

TEST(ExactMethod, AFittedPoleThatRDoesNotHaveMakesTheCountUnproven) {
  // The fit is given an extra pair at -5 +/- 100j (inside the band region) with a rank-1
  // residue; the exact R has no pole there, so P (and the count) cannot be trusted.
  const testing::OneModeLine line;
  const CoupledProblem problem = line.problem();
  const Band band = band30();
  const FastResult fast = solveFast(problem, band, FastOptions{});
  ImpedanceFit fit = fast.fit;
  const Complex fake(-5.0, 100.0);
  const Eigen::Index n = fit.poles.size();
  fit.poles.conservativeResize(n + 2);
  fit.poles(n) = fake;
  fit.poles(n + 1) = std::conj(fake);
  MatrixXcd residue = MatrixXcd::Zero(4, 2);
  residue(3, 0) = Complex(1e3, 2e2);
  fit.residues.push_back(residue);
  fit.residues.push_back(residue.conjugate());
  fit.ranks.push_back(1);
  fit.ranks.push_back(1);
  const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fit, band, {});
  EXPECT_EQ(exact.completeness.status, CompletenessStatus::kPoleUnconfirmed)
      << exact.completeness.message;
  EXPECT_NE(exact.completeness.message.find("could not be confirmed"), std::string::npos)
      << exact.completeness.message;
  // The same roots are still found and refined.
  EXPECT_EQ(values(exact.roots, RootKind::kBand).size(), 2u);
}

TEST(ExactMethod, WindingNumberCountsClosedFormRootsMinusPoles) {
  // det T of the one-mode line is T(s) = m s^2 + c s + k - s R(s): its zeros are the closed-
  // form quartic roots and its poles the two poles of R. Rectangles around each root (and
  // pole) with edges from 1e-3 to 0.5 of its modulus away, with the fewest initial contour
  // points (8 per edge, the rest adaptive), must wind exactly (zeros - poles inside) times.
  const testing::OneModeLine line;
  const CoupledProblem problem = line.problem();
  const std::vector<Complex> zeros = line.exactRoots();
  const std::vector<Complex> poles =
      testing::polynomialRoots({line.wp * line.wp, 2.0 * line.zp * line.wp, 1.0});
  std::vector<Complex> centres = zeros;
  centres.insert(centres.end(), poles.begin(), poles.end());
  const double omega_ref = 2.0 * line.wp;
  int checked = 0;
  for (const Complex& c : centres) {
    const double r = std::abs(c);
    for (const double near : {1e-3, 2e-2, 0.5}) {
      for (const double far : {3e-3, 0.3}) {
        const double re0 = c.real() - near * r;
        const double re1 = c.real() + far * r;
        const double im0 = c.imag() - far * r;
        const double im1 = c.imag() + near * r;
        const auto inside = [&](Complex z) {
          return z.real() > re0 && z.real() < re1 && z.imag() > im0 && z.imag() < im1;
        };
        const int expected = static_cast<int>(std::count_if(zeros.begin(), zeros.end(), inside)) -
                             static_cast<int>(std::count_if(poles.begin(), poles.end(), inside));
        for (const bool by_lu : {false, true}) {  // by modes (factored) and by LU
          const Winding w = windingNumber(problem, re0, re1, im0, im1, omega_ref, 8, 200000, by_lu);
          ASSERT_TRUE(w.ok) << c << " " << near << " " << far << " lu " << by_lu;
          EXPECT_EQ(w.winding, expected) << c << " " << near << " " << far << " lu " << by_lu;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 72);
}

TEST(ExactMethod, MissingCandidateIsFoundBySearch) {
  const testing::OneModeLine line;
  const CoupledProblem problem = line.problem();
  const Band band = band30();
  const FastResult fast = solveFast(problem, band, FastOptions{});
  // Keep only the candidate nearest the structural root: one band root is missing.
  const std::vector<Complex> all = line.exactRoots();
  const Complex structural = nearest(all, Complex(-2.0, 60.0));
  const std::vector<Complex> one = {nearest(fast.eigenvalues, structural)};
  const ExactResult exact = refineAndCount(problem, one, fast.fit, band, {});
  EXPECT_EQ(exact.completeness.status, CompletenessStatus::kRecovered)
      << exact.completeness.message;
  EXPECT_EQ(exact.completeness.recovered, 1);
  EXPECT_EQ(values(exact.roots, RootKind::kBand).size(), 2u);
}

TEST(ExactMethod, RealPoleLineMatchesCubic) {
  const testing::RealPoleLine line;
  const CoupledProblem problem = line.problem();
  const Band band = band30();
  const FastResult fast = solveFast(problem, band, FastOptions{});
  const std::vector<Complex> exact_roots = line.exactRoots();
  ASSERT_EQ(fast.eigenvalues.size(), 3u) << fast.briefReport();
  for (const Complex& z : exact_roots) {
    EXPECT_TRUE(relativelyNear(nearest(fast.eigenvalues, z), z, 1e-9));
  }
  const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
  EXPECT_EQ(exact.completeness.status, CompletenessStatus::kComplete);
}

TEST(ExactMethod, ThreeMassRationalAndDelayedAgreeWithFast) {
  for (double delay : {0.0, 0.003}) {
    const CoupledProblem problem = testing::threeMassProblem(delay);
    Band band;
    band.fmin_hz = 1.0;
    band.fmax_hz = 60.0;
    const FastResult fast = solveFast(problem, band, FastOptions{});
    ASSERT_NE(fast.status, FastStatus::kIllConditioned) << fast.briefReport();
    const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
    EXPECT_EQ(exact.completeness.status, CompletenessStatus::kComplete)
        << "delay " << delay << ": " << exact.completeness.message << "; " << fast.briefReport();
    int band_roots = 0;
    for (const Root& r : exact.roots) {
      if (r.kind != RootKind::kBand) continue;
      ++band_roots;
      EXPECT_TRUE(r.residual <= kResidualTolerance || r.further_change <= 1e-10)
          << r.s << " residual " << r.residual;
      EXPECT_TRUE(relativelyNear(nearest(fast.eigenvalues, r.s), r.s, kFastVsExact));
    }
    EXPECT_EQ(band_roots, 3) << "delay " << delay;
  }
}

TEST(ExactMethod, DecoupledLimitGivesStructuralEigenvalues) {
  // Two masses and a spring, free–free, stiffness-proportional damping C = beta K:
  // omega^2 = k (1/m1 + 1/m2), s^2 + beta omega^2 s + omega^2 = 0, plus s = 0 twice.
  const double m1 = 2.0e3, m2 = 5.0e2, k = 4.0e7, beta = 1e-3;
  MatrixXd m = MatrixXd::Zero(2, 2);
  m.diagonal() << m1, m2;
  MatrixXd kk(2, 2);
  kk << k, -k, -k, k;
  const CoupledProblem problem(m, beta * kk, kk, CouplingDofs{0, 1, 1},
                               [](Complex) { return MatrixXcd::Zero(4, 2).eval(); });
  Band band;
  band.fmin_hz = 1.0;
  band.fmax_hz = 60.0;
  const double w2 = k * (1.0 / m1 + 1.0 / m2);
  const std::vector<Complex> expected = testing::polynomialRoots({w2, beta * w2, 1.0});
  const FastResult fast = solveWithFit(
      problem, ImpedanceFit{MatrixXd::Zero(4, 2), MatrixXd::Zero(4, 2), VectorXcd(), {}, {}},
      band.omegaMax());
  ASSERT_EQ(fast.eigenvalues.size(), 4u);
  for (const Complex& z : expected) {
    EXPECT_TRUE(relativelyNear(nearest(fast.eigenvalues, z), z, kRootTolerance));
  }
  const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
  const std::vector<Complex> in_band = values(exact.roots, RootKind::kBand);
  ASSERT_EQ(in_band.size(), 1u);
  EXPECT_TRUE(relativelyNear(in_band[0], expected[0].imag() > 0 ? expected[0] : expected[1],
                             kRootTolerance));
  EXPECT_EQ(values(exact.roots, RootKind::kRigidBody).size(), 1u);  // s = 0 (upper half)
  for (const Root& r : exact.roots) {
    if (r.kind != RootKind::kRigidBody) continue;
    // Near zero: listed as the fast method gives it (a double root of det T at s = 0, on
    // which Newton would converge only linearly), not refined, with its exact residual.
    EXPECT_EQ(r.iterations, 0);
    EXPECT_FALSE(r.converged);
    EXPECT_LE(r.residual, 1e-12);
  }
  EXPECT_EQ(exact.completeness.status, CompletenessStatus::kComplete);
}

TEST(ExactMethod, RigidStructureLimitGivesPropulsionMode) {
  // A very heavy, very stiff structure: the coupled root near the feed-line mode tends to
  // the pole of R, s^2 + 2 zp wp s + wp^2 = 0, as the structure mass grows.
  testing::OneModeLine line;
  const Complex pole = testing::polynomialRoots({line.wp * line.wp, 2 * line.zp * line.wp, 1.0})[0];
  const Complex p = pole.imag() > 0 ? pole : std::conj(pole);
  double previous = 1.0;
  for (double mass : {1e6, 1e7, 1e8}) {
    line.m = mass;
    line.k = mass * 200.0 * 200.0;
    line.c = 2.0 * 0.02 * mass * 200.0;
    const CoupledProblem problem = line.problem();
    const Band band = band30();
    const FastResult fast = solveFast(problem, band, FastOptions{});
    const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
    const std::vector<Complex> in_band = values(exact.roots, RootKind::kBand);
    ASSERT_EQ(in_band.size(), 1u);
    const double d = std::abs(in_band[0] - p) / std::abs(p);
    EXPECT_LT(d, 0.2 * previous);  // O(1/m)
    previous = d;
  }
  EXPECT_LT(previous, 1e-4);
}

TEST(DirectMethod, FindsTheOneModeLineRoots) {
  const testing::OneModeLine line;
  const CoupledProblem problem = line.problem();
  const DirectResult direct = solveDirect(problem, band30(), DirectOptions{});
  std::vector<Complex> found;
  for (const Root& r : direct.roots) found.push_back(r.s);
  ASSERT_EQ(found.size(), 2u);
  for (const Complex& z : line.exactRoots()) {
    if (z.imag() > 0.0) {
      EXPECT_TRUE(relativelyNear(nearest(found, z), z, kRootTolerance));
    }
  }
}

/// The one-mode line on DOF 0 and two identical oscillators m s^2 + c s + k on DOFs 1 and 2,
/// coupled to each other by `gamma` s in T(1, 2) only (a non-symmetric damping term). With
/// gamma = 0 the oscillator's root z is a semisimple double root of det T (T(z) has a
/// two-dimensional null space); with gamma != 0 it is a defective one (det T is unchanged,
/// (m s^2 + c s + k)^2 times the line's factor, but T(z) has rank n - 1 and a Jordan chain of
/// length 2). Either way det T has a zero of order 2 at the closed-form z.
struct LineAndTwinOscillators {
  double m = 500.0, zeta = 0.03, omega = 2.0 * 3.141592653589793 * 20.0;
  double gamma = 0.0;
  [[nodiscard]] Complex root() const {
    return {-zeta * omega, omega * std::sqrt(1.0 - zeta * zeta)};
  }
  [[nodiscard]] CoupledProblem problem() const {
    const testing::OneModeLine line;
    MatrixXd mass = MatrixXd::Zero(3, 3);
    MatrixXd damping = MatrixXd::Zero(3, 3);
    MatrixXd stiffness = MatrixXd::Zero(3, 3);
    mass.diagonal() << line.m, m, m;
    damping.diagonal() << line.c, 2.0 * zeta * omega * m, 2.0 * zeta * omega * m;
    damping(1, 2) = gamma;
    stiffness.diagonal() << line.k, m * omega * omega, m * omega * omega;
    return CoupledProblem(mass, damping, stiffness, CouplingDofs{0, 0, 0}, line.impedance());
  }
};

/// The multiplicity of a double root from the null space of T(z) (semisimple) or, when that
/// certificate does not hold (defective), from the winding of det T around it: listed twice
/// at the closed-form root either way, and the count complete. The defective coupling gamma
/// from 300 down to 3e-4 N s/m takes the Jordan pair's second singular value of T(z) down
/// towards the certificate's gap threshold, where null vectors accurate only to ~1e-4 would
/// certify the defective root simple (and the count would miss one).
TEST(ExactMethod, DoubleRootSemisimpleOrDefectiveIsListedTwice) {
  constexpr double kSemisimpleTolerance = 1e-10;  // a semisimple root is well conditioned
  constexpr double kDefectiveTolerance = 1e-6;    // a Jordan pair: ~ sqrt(eps) conditioning
  for (const double gamma : {0.0, 300.0, 3.0, 0.03, 3e-4}) {
    LineAndTwinOscillators twin;
    twin.gamma = gamma;
    const CoupledProblem problem = twin.problem();
    const Band band = band30();
    const FastResult fast = solveFast(problem, band, FastOptions{});
    const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
    EXPECT_EQ(exact.completeness.status, CompletenessStatus::kComplete)
        << "gamma " << gamma << ": " << exact.completeness.message;
    const double tolerance = gamma == 0.0 ? kSemisimpleTolerance : kDefectiveTolerance;
    int at_z = 0;
    for (const Root& r : exact.roots)
      if (relativelyNear(r.s, twin.root(), tolerance)) ++at_z;
    EXPECT_EQ(at_z, 2) << "gamma " << gamma;
    EXPECT_EQ(exact.completeness.count, 4) << "gamma " << gamma;  // z twice, the line's two
  }
}

/// The one-mode line whose uncoupled structural root lies exactly on the upper edge of the
/// band region (Im s = 2 pi fmax): by modes the contour tracks the coupling factor, which has
/// a pole there; the edges are placed clear of the uncoupled roots as of the known ones, and
/// the count is complete.
TEST(ExactMethod, UncoupledStructuralRootOnAnEdgeLeavesTheCountComplete) {
  const Band band = band30();
  testing::OneModeLine line;
  constexpr double kZeta = 0.02;
  const double omega_n = band.omegaMax() / std::sqrt(1.0 - kZeta * kZeta);
  line.c = 2.0 * kZeta * omega_n * line.m;
  line.k = line.m * omega_n * omega_n;
  const CoupledProblem problem = line.problem();
  const FastResult fast = solveFast(problem, band, FastOptions{});
  const ExactResult exact = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
  EXPECT_EQ(exact.completeness.status, CompletenessStatus::kComplete) << exact.completeness.message;
  for (const Complex& z : line.exactRoots()) {
    if (!(z.imag() > band.omegaMin() && z.imag() < exact.completeness.region_im_max)) continue;
    EXPECT_TRUE(relativelyNear(nearest(values(exact.roots, RootKind::kBand), z), z, kRootTolerance))
        << z;
  }
}

TEST(ExactMethod, IterationCapGivesNotConverged) {
  const testing::OneModeLine line;
  const CoupledProblem problem = line.problem();
  const Band band = band30();
  const FastResult fast = solveFast(problem, band, FastOptions{});
  std::vector<Complex> shifted;
  for (const Complex& z : fast.eigenvalues) shifted.push_back(z * Complex(1.05, 0.0));
  RefineOptions options;
  options.max_iterations = 1;
  const ExactResult exact = refineAndCount(problem, shifted, fast.fit, band, options);
  EXPECT_GT(exact.not_converged, 0);
}

TEST(Options, BadValuesNameTheOption) {
  FastOptions fast;
  fast.fit_order = -1;
  EXPECT_THROW(
      {
        try {
          fast.validate();
        } catch (const InputError& e) {
          EXPECT_NE(std::string(e.what()).find("fit_order"), std::string::npos) << e.what();
          EXPECT_NE(std::string(e.what()).find("found -1"), std::string::npos) << e.what();
          throw;
        }
      },
      InputError);
  RefineOptions refine;
  refine.tolerance = 0.5;
  EXPECT_THROW(refine.validate(), InputError);
  Band band;
  band.fmax_hz = 0.5;
  EXPECT_THROW(band.validate(), InputError);
  DirectOptions direct;
  direct.damping_ratios.clear();
  EXPECT_THROW(direct.validate(), InputError);
}

}  // namespace
}  // namespace lvstab::pogo
