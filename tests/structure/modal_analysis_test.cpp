// Modes against closed forms: 2-DOF chain, chain of n equal masses, free–free uniform bar.
#include "lvstab/structure/modal_analysis.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "structure_test_util.h"
#include "test_support.h"

namespace lvstab::structure {
namespace {

using testutil::chainYaml;
using testutil::modelFromYaml;
using testutil::uniformBarYaml;

/// Eigenvalues of a well-conditioned small problem: a few ulps of the stiffness scale.
constexpr double kTightRelative = 1e-11;
/// Sparse Lanczos (tolerance 1e-10) against the dense solver.
constexpr double kSparseVsDense = 1e-8;

TEST(ModalAnalysis, TwoDofChainClosedForm) {
  // m1 = 3000 kg, m2 = 12000 kg, k = 1.5e8 N/m: omega^2 = k (1/m1 + 1/m2), x2/x1 = -m1/m2.
  const double m1 = 3000.0;
  const double m2 = 12000.0;
  const double k = 1.5e8;
  const StructuralModel model = modelFromYaml(
      "structure:\n"
      "  nodes: [{id: payload, mass: 3000.0}, {id: stage2_top, mass: 12000.0}]\n"
      "  springs: [{between: [payload, stage2_top], stiffness: 1.5e8}]\n");
  const ModalResult modes = computeModes(model);
  ASSERT_TRUE(modes.ok()) << modes.fullReport();
  ASSERT_EQ(modes.size(), 2);
  EXPECT_TRUE(modes.rigid[0]);
  EXPECT_FALSE(modes.rigid[1]);
  EXPECT_EQ(modes.omega_rad_s(0), 0.0);
  const double omega2 = k * (1.0 / m1 + 1.0 / m2);
  EXPECT_TRUE(testing::relativelyNear(modes.omega_squared(1), omega2, kTightRelative));
  EXPECT_TRUE(
      testing::relativelyNear(modes.frequency_hz(1), std::sqrt(omega2) / kTwoPi, kTightRelative));
  // Rigid mode: uniform, generalized mass (unit max displacement) = total mass.
  EXPECT_NEAR(modes.shapes(0, 0), modes.shapes(1, 0), kTightRelative * modes.shapes(0, 0));
  EXPECT_TRUE(testing::relativelyNear(modes.generalized_mass_kg(0), m1 + m2, kTightRelative));
  // Elastic mode: x2/x1 = -m1/m2; mass-normalised.
  const VectorXd phi = modes.shapes.col(1);
  EXPECT_TRUE(testing::relativelyNear(phi(1) / phi(0), -m1 / m2, kTightRelative));
  EXPECT_NEAR(testutil::bilinear(model.M(), phi, phi), 1.0, kTightRelative);
  // Unit-max generalized mass: phi = (1, -m1/m2) => m1 + m1^2/m2.
  EXPECT_TRUE(
      testing::relativelyNear(modes.generalized_mass_kg(1), m1 + m1 * m1 / m2, kTightRelative));
}

TEST(ModalAnalysis, ChainOfEqualMassesClosedForm) {
  // lambda_j = 4 k/m sin^2(j pi / 2n), j = 0..n-1 (free–free chain).
  const int n = 12;
  const double m = 2500.0;
  const double k = 4.0e7;
  const StructuralModel model = modelFromYaml(chainYaml(n, m, k));
  const ModalResult modes = computeModes(model);
  ASSERT_TRUE(modes.ok()) << modes.fullReport();
  ASSERT_EQ(modes.size(), n);
  EXPECT_EQ(modes.rigidCount(), 1u);
  for (int j = 1; j < n; ++j) {
    const double s = std::sin(j * std::numbers::pi / (2.0 * n));
    const double expected = 4.0 * k / m * s * s;
    EXPECT_TRUE(testing::relativelyNear(modes.omega_squared(j), expected, kTightRelative))
        << "mode " << j;
  }
  const MatrixXd PtMP = modes.shapes.transpose() * (model.M() * modes.shapes);
  EXPECT_TRUE(testing::matricesNear(PtMP, MatrixXd::Identity(n, n), kTightRelative,
                                    testing::Tolerance::kAbsolute));
}

TEST(ModalAnalysis, ConnectedFreeFreeChainHasOneRigidMode) {
  const StructuralModel model = modelFromYaml(chainYaml(40, 1.0e4, 2.0e9));
  const ModalResult modes = computeModes(model);
  ASSERT_TRUE(modes.ok());
  EXPECT_EQ(modes.rigidCount(), 1u);
  EXPECT_TRUE(modes.rigid[0]);
  EXPECT_EQ(countRigidModes(model.M(), model.K()), 1);
  EXPECT_TRUE(testing::relativelyNear(modes.generalized_mass_kg(0), model.rigidBodyMass(), 1e-10));
}

TEST(ModalAnalysis, SingleDofIsOneRigidMode) {
  const StructuralModel model = modelFromYaml("structure:\n  nodes: [{id: a, mass: 5.0}]\n");
  const ModalResult modes = computeModes(model);
  ASSERT_TRUE(modes.ok());
  ASSERT_EQ(modes.size(), 1);
  EXPECT_TRUE(modes.rigid[0]);
  EXPECT_NEAR(modes.shapes(0, 0), 1.0 / std::sqrt(5.0), 1e-15);
}

// Exact discrete eigenvalues of a uniform free–free bar of N equal elements (h = L/N), mode j,
// theta = j pi / N (standing waves of the FE chain):
//   consistent mass: omega_h^2 = 6 (a/h)^2 (1 - cos theta) / (2 + cos theta)
//   lumped mass:     omega_h^2 = 2 (a/h)^2 (1 - cos theta)
double discreteBarOmega2(double a, double h, int j, int elements, bool consistent) {
  const double c = std::cos(j * std::numbers::pi / elements);
  return consistent ? 6.0 * a * a / (h * h) * (1.0 - c) / (2.0 + c)
                    : 2.0 * a * a / (h * h) * (1.0 - c);
}

struct BarCase {
  double length_m = 30.0;
  double ea = 4.0e10;
  double mass_per_length = 1200.0;
  [[nodiscard]] double a() const { return std::sqrt(ea / mass_per_length); }
  [[nodiscard]] double exactHz(int j) const { return j * a() / (2.0 * length_m); }
};

TEST(ModalAnalysis, UniformBarMatchesDiscreteClosedForm) {
  const BarCase bar;
  for (const bool consistent : {true, false}) {
    const int elements = 20;
    const StructuralModel model = modelFromYaml(uniformBarYaml(
        bar.length_m, bar.ea, bar.mass_per_length, elements, consistent ? "consistent" : "lumped"));
    ASSERT_EQ(model.size(), elements + 1);
    const ModalResult modes = computeModes(model);
    ASSERT_TRUE(modes.ok());
    EXPECT_EQ(modes.rigidCount(), 1u);
    const double h = bar.length_m / elements;
    for (int j = 1; j <= elements; ++j) {
      EXPECT_TRUE(testing::relativelyNear(
          modes.omega_squared(j), discreteBarOmega2(bar.a(), h, j, elements, consistent), 1e-10))
          << (consistent ? "consistent" : "lumped") << " mode " << j;
    }
    EXPECT_TRUE(testing::relativelyNear(modes.generalized_mass_kg(0),
                                        bar.mass_per_length * bar.length_m, 1e-10));
    // The discrete modes are cos(j pi i / N) at the nodes, unit at the ends, so the generalized
    // mass (unit maximum) is sum m_i cos^2: lumped m'L/2 exactly, consistent
    // m'L/2 (2 + cos theta) / 3.
    for (int j = 1; j <= elements - 1; ++j) {
      const double c = std::cos(j * std::numbers::pi / elements);
      const double half = 0.5 * bar.mass_per_length * bar.length_m;
      EXPECT_TRUE(testing::relativelyNear(modes.generalized_mass_kg(j),
                                          consistent ? half * (2.0 + c) / 3.0 : half, 1e-9))
          << j;
    }
  }
}

TEST(ModalAnalysis, UniformBarConvergesAtSecondOrder) {
  // f_j -> j a / (2 L); consistent mass from above, lumped from below, error ~ h^2 with the
  // leading term (j pi h / L)^2 / 24 of the relative frequency error.
  const BarCase bar;
  const std::vector<int> meshes = {10, 20, 40, 80};
  for (const bool consistent : {true, false}) {
    for (int j = 1; j <= 3; ++j) {
      std::vector<double> errors;
      for (int elements : meshes) {
        ModalOptions options;
        options.max_modes = 4;
        const ModalResult modes = computeModes(
            modelFromYaml(uniformBarYaml(bar.length_m, bar.ea, bar.mass_per_length, elements,
                                         consistent ? "consistent" : "lumped")),
            options);
        ASSERT_TRUE(modes.ok());
        const double relative = (modes.frequency_hz(j) - bar.exactHz(j)) / bar.exactHz(j);
        if (consistent) {
          EXPECT_GT(relative, 0.0) << "consistent mass converges from above";
        } else {
          EXPECT_LT(relative, 0.0) << "lumped mass converges from below";
        }
        errors.push_back(std::abs(relative));
      }
      for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
        const double order = std::log2(errors[i] / errors[i + 1]);
        EXPECT_NEAR(order, 2.0, 0.1) << "mode " << j << " mesh " << meshes[i];
      }
      const double h = bar.length_m / meshes.back();
      const double leading = std::pow(j * std::numbers::pi * h / bar.length_m, 2) / 24.0;
      EXPECT_NEAR(errors.back() / leading, 1.0, 0.02) << "mode " << j;
    }
  }
}

TEST(ModalAnalysis, SparsePathEqualsDensePathOn300DofBar) {
  const BarCase bar;
  const StructuralModel model =
      modelFromYaml(uniformBarYaml(bar.length_m, bar.ea, bar.mass_per_length, 299, "consistent"));
  ASSERT_EQ(model.size(), 300);
  ModalOptions options;
  options.cutoff_frequency_hz = 20.5 * bar.exactHz(1);  // rigid + 20 elastic modes
  options.method = ModalMethod::kDense;
  const ModalResult dense = computeModes(model, options);
  options.method = ModalMethod::kSparse;
  const ModalResult sparse = computeModes(model, options);
  ASSERT_TRUE(dense.ok()) << dense.fullReport();
  ASSERT_TRUE(sparse.ok()) << sparse.fullReport();
  EXPECT_EQ(sparse.method_used, ModalMethod::kSparse);
  EXPECT_EQ(sparse.sturm_count, 21);
  ASSERT_EQ(dense.size(), 21);
  ASSERT_EQ(sparse.size(), 21);
  EXPECT_EQ(sparse.rigidCount(), 1u);
  for (Eigen::Index k = 1; k < dense.size(); ++k) {
    EXPECT_TRUE(
        testing::relativelyNear(sparse.frequency_hz(k), dense.frequency_hz(k), kSparseVsDense))
        << "mode " << k;
    // Same shape (both mass-normalised, sign fixed by the largest entry).
    const double overlap =
        std::abs(testutil::bilinear(model.M(), sparse.shapes.col(k), dense.shapes.col(k)));
    EXPECT_NEAR(overlap, 1.0, kSparseVsDense) << "mode " << k;
  }
}

TEST(ModalAnalysis, SparsePathOnLargeBarFindsEveryModeBelowCutoff) {
  const BarCase bar;
  const int elements = 3000;
  const StructuralModel model =
      modelFromYaml(uniformBarYaml(bar.length_m, bar.ea, bar.mass_per_length, elements, "lumped"));
  ModalOptions options;
  options.cutoff_frequency_hz = 8.5 * bar.exactHz(1);
  const ModalResult modes = computeModes(model, options);  // auto: sparse
  ASSERT_TRUE(modes.ok()) << modes.fullReport();
  EXPECT_EQ(modes.method_used, ModalMethod::kSparse);
  ASSERT_EQ(modes.size(), 9);
  const double h = bar.length_m / elements;
  for (int j = 1; j <= 8; ++j) {
    EXPECT_TRUE(testing::relativelyNear(modes.omega_squared(j),
                                        discreteBarOmega2(bar.a(), h, j, elements, false), 1e-7))
        << "mode " << j;
  }
}

TEST(ModalAnalysis, FourIdenticalEnginesGiveATripleModeOnTheSparsePath) {
  // Four engines (m_e, k) on springs at the aft node of a bar: the three out-of-phase engine
  // motions leave the structure at rest, so omega^2 = k / m_e exactly, three times. Lanczos must
  // find all three copies; the Sturm count checks that it did.
  const double m_e = 500.0;
  const double k = 2.0e8;
  std::string extra = "  nodes:\n";
  for (int e = 1; e <= 4; ++e) extra += fmt::format("    - {{id: e{}, mass: {}}}\n", e, m_e);
  extra += "  springs:\n";
  for (int e = 1; e <= 4; ++e) {
    extra += fmt::format("    - {{between: [e{}, aft], stiffness: {}}}\n", e, k);
  }
  const StructuralModel model =
      modelFromYaml(uniformBarYaml(40.0, 2.0e10, 1000.0, 1500, "consistent", extra));
  ModalOptions options;
  options.cutoff_frequency_hz = 200.0;
  options.method = ModalMethod::kSparse;
  const ModalResult modes = computeModes(model, options);
  ASSERT_TRUE(modes.ok()) << modes.fullReport();
  EXPECT_EQ(modes.sturm_count, modes.size());
  int copies = 0;
  for (Eigen::Index j = 0; j < modes.size(); ++j) {
    if (std::abs(modes.omega_squared(j) / (k / m_e) - 1.0) < 1e-9) ++copies;
  }
  EXPECT_EQ(copies, 3);
}

TEST(ModalAnalysis, SparseCutoffBelowTheFirstElasticMode) {
  const BarCase bar;
  const StructuralModel model =
      modelFromYaml(uniformBarYaml(bar.length_m, bar.ea, bar.mass_per_length, 999, "lumped"));
  ModalOptions options;
  options.cutoff_frequency_hz = 0.5 * bar.exactHz(1);
  options.method = ModalMethod::kSparse;
  const ModalResult modes = computeModes(model, options);
  ASSERT_TRUE(modes.ok()) << modes.fullReport();
  ASSERT_EQ(modes.size(), 1);
  EXPECT_TRUE(modes.rigid[0]);
  // The rigid mode of a chain is uniform: phi = 1 / sqrt(total mass).
  const double expected = 1.0 / std::sqrt(bar.mass_per_length * bar.length_m);
  EXPECT_LT((modes.shapes.col(0).array() - expected).abs().maxCoeff(), 1e-9 * expected);
}

TEST(ModalAnalysis, CutoffAndMaxModes) {
  const StructuralModel model = modelFromYaml(chainYaml(10, 1.0, 1.0));
  ModalOptions options;
  // lambda_j = 4 sin^2(j pi / 20): cut between modes 3 and 4.
  const double s3 = std::sin(3.5 * std::numbers::pi / 20.0);
  options.cutoff_frequency_hz = 2.0 * s3 / kTwoPi;
  EXPECT_EQ(computeModes(model, options).size(), 4);
  options.max_modes = 2;
  EXPECT_EQ(computeModes(model, options).size(), 2);
}

TEST(ModalOptions, ValidateNamesTheOption) {
  ModalOptions options;
  options.cutoff_frequency_hz = -1.0;
  try {
    options.validate();
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "ModalOptions.cutoff_frequency_hz: expected a positive frequency (Hz) or "
                 "infinity, found -1");
  }
  options = ModalOptions{};
  options.method = ModalMethod::kSparse;
  EXPECT_THROW(options.validate(), InputError);  // needs a cut-off
  options = ModalOptions{};
  options.rigid_tolerance = 0.5;
  EXPECT_THROW(options.validate(), InputError);
}

TEST(ModalAnalysis, IterationCapGivesNotConverged) {
  const BarCase bar;
  const StructuralModel model =
      modelFromYaml(uniformBarYaml(bar.length_m, bar.ea, bar.mass_per_length, 999, "consistent"));
  ModalOptions options;
  options.cutoff_frequency_hz = 40.5 * bar.exactHz(1);
  options.method = ModalMethod::kSparse;
  options.max_iterations = 1;
  options.lanczos_tolerance = 1e-14;
  const ModalResult modes = computeModes(model, options);
  EXPECT_EQ(modes.status, ModalStatus::kNotConverged) << modes.fullReport();
  EXPECT_NE(modes.briefReport().find("not converged"), std::string::npos);
}

TEST(ModalAnalysis, DenseRefusesHugeModelsWithoutCutoff) {
  const StructuralModel model = modelFromYaml(chainYaml(30, 1.0, 1.0));
  ModalOptions options;
  options.dense_hard_limit = 20;
  EXPECT_THROW(computeModes(model, options), InputError);
}

}  // namespace
}  // namespace lvstab::structure
