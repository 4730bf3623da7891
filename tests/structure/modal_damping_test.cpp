// Modal damping: Phi^T C Phi = diag(2 zeta_k omega_k), rigid modes undamped.
#include "lvstab/structure/modal_damping.h"

#include <cmath>

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "structure_test_util.h"
#include "test_support.h"

namespace lvstab::structure {
namespace {

/// Rounding of n x n products of SI-sized matrices, relative to the largest entry.
constexpr double kProductRelative = 1e-10;

MatrixXd modalDampingInModalCoordinates(const StructuralModel& model) {
  const ModalResult modes = computeModes(model);
  EXPECT_TRUE(modes.ok());
  const MatrixXd C = MatrixXd(model.C());
  return modes.shapes.transpose() * C * modes.shapes;
}

TEST(ModalDamping, OneRatioForEveryElasticMode) {
  const StructuralModel model =
      testutil::modelFromYaml(testutil::chainYaml(8, 1500.0, 6.0e7, "  damping: {modal: 0.02}\n"));
  const ModalResult modes = computeModes(model);
  const MatrixXd modal = modalDampingInModalCoordinates(model);
  VectorXd expected = 2.0 * 0.02 * modes.omega_rad_s;
  expected(0) = 0.0;  // rigid
  EXPECT_TRUE(testing::matricesNear(modal, MatrixXd(expected.asDiagonal()), kProductRelative,
                                    testing::Tolerance::kRelative));
  // C annihilates the rigid translation: no damping force for a rigid motion.
  const VectorXd ones = VectorXd::Ones(model.size());
  const VectorXd force = MatrixXd(model.C()) * ones;
  EXPECT_LT(force.cwiseAbs().maxCoeff(),
            kProductRelative * MatrixXd(model.C()).cwiseAbs().maxCoeff());
}

TEST(ModalDamping, RatioPerModeByAscendingFrequency) {
  const std::vector<double> zeta = {0.01, 0.02, 0.03, 0.015, 0.05};
  const StructuralModel model = testutil::modelFromYaml(testutil::chainYaml(
      6, 100.0, 1.0e6, "  damping: {modal: [0.01, 0.02, 0.03, 0.015, 0.05]}\n"));
  const ModalResult modes = computeModes(model);
  const MatrixXd modal = modalDampingInModalCoordinates(model);
  VectorXd expected = VectorXd::Zero(6);
  for (int k = 1; k < 6; ++k)
    expected(k) = 2.0 * zeta[static_cast<std::size_t>(k - 1)] * modes.omega_rad_s(k);
  EXPECT_TRUE(testing::matricesNear(modal, MatrixXd(expected.asDiagonal()), kProductRelative,
                                    testing::Tolerance::kRelative));
}

TEST(ModalDamping, TwoDofClosedForm) {
  // One elastic mode, phi = (1, -m1/m2) / sqrt(m1 + m1^2/m2): C = 2 zeta omega (M phi)(M phi)^T.
  const double m1 = 3000.0;
  const double m2 = 12000.0;
  const double k = 1.5e8;
  const double zeta = 0.03;
  const StructuralModel model = testutil::modelFromYaml(
      "structure:\n"
      "  nodes: [{id: a, mass: 3000.0}, {id: b, mass: 12000.0}]\n"
      "  springs: [{between: [a, b], stiffness: 1.5e8}]\n"
      "  damping: {modal: 0.03}\n");
  const double omega = std::sqrt(k * (1.0 / m1 + 1.0 / m2));
  // M phi = (m1, -m1) / sqrt(m1 + m1^2/m2), so C = c0 [1 -1; -1 1] with:
  const double c0 = 2.0 * zeta * omega * m1 * m1 / (m1 + m1 * m1 / m2);
  MatrixXd expected(2, 2);
  expected << c0, -c0, -c0, c0;
  EXPECT_TRUE(
      testing::matricesNear(MatrixXd(model.C()), expected, 1e-12, testing::Tolerance::kRelative));
}

TEST(ModalDamping, LowRankFactorMatchesDenseAndApply) {
  const StructuralModel model =
      testutil::modelFromYaml(testutil::uniformBarYaml(20.0, 1.0e10, 900.0, 60, "consistent"));
  ModalOptions options;
  options.max_modes = 6;
  const ModalResult modes = computeModes(model, options);
  const ModalDampingFactor f =
      modalDampingFactor(model.M(), modes, DampingDescription::modal({0.04}));
  ASSERT_EQ(f.coefficients.size(), 5);
  const MatrixXd C = f.dense();
  const MatrixXd modal = modes.shapes.transpose() * C * modes.shapes;
  VectorXd expected = 2.0 * 0.04 * modes.omega_rad_s;
  EXPECT_TRUE(testing::matricesNear(modal, MatrixXd(expected.asDiagonal()), kProductRelative,
                                    testing::Tolerance::kRelative));
  const VectorXd v = VectorXd::LinSpaced(model.size(), -1.0, 2.0);
  EXPECT_TRUE(testing::matricesNear(MatrixXd(f.apply(v)), MatrixXd(C * v), 1e-12,
                                    testing::Tolerance::kRelative));
  EXPECT_THROW((void)modalDampingFactor(model.M(), modes, DampingDescription::none()), InputError);
}

TEST(ModalDamping, LargeModelsKeepTheDescriptionOnly) {
  const StructuralModel model = testutil::modelFromYaml(
      testutil::uniformBarYaml(20.0, 1.0e10, 900.0, static_cast<int>(kModalDampingAssemblyLimit),
                               "lumped", "  damping: {modal: 0.02}\n"));
  EXPECT_FALSE(model.hasAssembledDamping());
  EXPECT_THROW((void)model.C(), InputError);
}

TEST(ModalDamping, ShortListIsRejectedByTheModel) {
  EXPECT_THROW(
      (void)StructuralModel::assemble(SparseMatrixd(MatrixXd::Identity(3, 3).sparseView()),
                                      SparseMatrixd(MatrixXd::Zero(3, 3).sparseView()),
                                      {"a", "b", "c", "d"}, DampingDescription::modal({0.1, 0.2})),
      InputError);
}

}  // namespace
}  // namespace lvstab::structure
