// The fast method's fit as a guide of the exact method (fast_method.h: fittedProblem,
// withFittedNewtonDerivative; margins.h: the guided margins): its derivative against a closed
// form, and every guided result against the same quantity computed on the exact R alone.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/exact_method.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/margins.h"
#include "lvstab/pogo/vehicle.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

constexpr double kDerivativeTolerance = 1e-13;  // closed form, relative to the largest entry
constexpr double kSameRoot = 1e-12;             // Newton's fixed point is the exact T's root
constexpr double kSameMargin = 1e-9;            // the neutral point solved on the exact T both ways

CoupledProblem exampleProblem(const std::string& name) {
  const model::Vehicle v = model::loadVehicle(lvstab::testing::sourcePath("examples/" + name));
  return coupledProblem(*v.structure, *v.propulsion);
}

// R(s) = s M + D + c/(s - a) + conj(c)/(s - conj(a)): R'(s) = M - c/(s - a)^2 - conj(c)/(s -
// conj(a))^2, written out here entry by entry.
TEST(FitGuide, DerivativeOfTheFitIsTheClosedFormOfItsPoleResidueForm) {
  ImpedanceFit fit;
  fit.M_pq = MatrixXd::Constant(2, 1, 3.0);
  fit.D_pq = MatrixXd::Constant(2, 1, -1.0);
  const Complex a(-2.0, 40.0);
  fit.poles.resize(2);
  fit.poles << a, std::conj(a);
  MatrixXcd c(2, 1);
  c << Complex(5.0, 1.0), Complex(-0.5, 2.0);
  fit.residues = {c, c.conjugate()};
  fit.ranks = {1, 1};
  for (const Complex s : {Complex(0.0, 35.0), Complex(-1.0, 41.0), Complex(3.0, -7.0)}) {
    const MatrixXcd d = fit.derivative(s);
    for (Eigen::Index i = 0; i < 2; ++i) {
      const Complex expected = 3.0 - c(i, 0) / ((s - a) * (s - a)) -
                               std::conj(c(i, 0)) / ((s - std::conj(a)) * (s - std::conj(a)));
      EXPECT_LE(std::abs(d(i, 0) - expected), kDerivativeTolerance * std::abs(expected)) << s;
    }
  }
}

// Newton with R' from the fit converges to the roots of the exact T: the same roots as Newton
// with the difference stencil on the exact R, on a one-system and a two-propellant example.
TEST(FitGuide, NewtonWithTheFittedDerivativeFindsTheRootsOfTheExactT) {
  for (const std::string name : {"stage1_60s.yaml", "stage1_lox_kerosene_engine_out.yaml"}) {
    const CoupledProblem problem = exampleProblem(name);
    const Band band;
    const FastResult fast = solveFast(problem, band, FastOptions{});
    const ExactResult stencil = refineAndCount(problem, fast.eigenvalues, fast.fit, band, {});
    const ExactResult guided = refineAndCount(withFittedNewtonDerivative(problem, fast.fit),
                                              fast.eigenvalues, fast.fit, band, {});
    ASSERT_EQ(guided.completeness.status, CompletenessStatus::kComplete) << name;
    ASSERT_EQ(stencil.roots.size(), guided.roots.size()) << name;
    for (std::size_t i = 0; i < guided.roots.size(); ++i) {
      const Complex a = stencil.roots[i].s;
      const Complex b = guided.roots[i].s;
      EXPECT_LE(std::abs(a - b), kSameRoot * std::max(std::abs(a), band.omegaMax()))
          << name << " root " << i << ": " << a << " vs " << b;
    }
  }
}

// The margins walked on the fit and solved on the exact T equal those walked on the exact T,
// for every band root of the stable and the unstable one-system examples.
TEST(FitGuide, GuidedMarginsEqualTheMarginsWalkedOnTheExactR) {
  for (const std::string name : {"stage1_60s.yaml", "stage1_60s_unstable.yaml"}) {
    const CoupledProblem problem = exampleProblem(name);
    PogoOptions options;
    options.margins = MarginScope::kNone;
    const PogoResult r = analyze(problem, options);
    const CoupledProblem guide = fittedProblem(problem, r.fast->fit);
    const double omega_ref = options.band.omegaMax();
    int compared = 0;
    for (const Root& root : r.roots) {
      if (root.kind != RootKind::kBand) continue;
      const RootMargins exact = rootMargins(problem, root.s, omega_ref);
      const RootMargins guided = rootMargins(problem, guide, root.s, omega_ref);
      const Margin* e[] = {&exact.gain, &exact.phase, &exact.damping};
      const Margin* g[] = {&guided.gain, &guided.phase, &guided.damping};
      for (int k = 0; k < 3; ++k) {
        ASSERT_EQ(e[k]->found, g[k]->found) << name << " " << root.s << " " << k;
        EXPECT_EQ(e[k]->beyond_limit, g[k]->beyond_limit) << name << " " << root.s << " " << k;
        if (!e[k]->found) continue;
        ++compared;
        EXPECT_LE(std::abs(e[k]->value - g[k]->value),
                  kSameMargin * std::max(1.0, std::abs(e[k]->value)))
            << name << " " << root.s << " " << toString(e[k]->parameter);
        EXPECT_LE(std::abs(e[k]->neutral_frequency_hz - g[k]->neutral_frequency_hz),
                  kSameMargin * e[k]->neutral_frequency_hz);
      }
    }
    EXPECT_GT(compared, 0) << name;
  }
}

}  // namespace
}  // namespace lvstab::pogo
