// Craig–Bampton reduction keeps the low modes of the full model and the kept DOFs physical.
#include "lvstab/structure/craig_bampton.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "lvstab/core/error.h"
#include "structure_test_util.h"
#include "test_support.h"

namespace lvstab::structure {
namespace {

struct Bar {
  double length = 40.0;
  double ea = 2.0e10;
  double mpl = 1000.0;
  int elements = 200;
  [[nodiscard]] double f1() const { return std::sqrt(ea / mpl) / (2.0 * length); }
};

StructuralModel barModel(const Bar& bar, const std::string& extra = "") {
  return testutil::modelFromYaml(
      testutil::uniformBarYaml(bar.length, bar.ea, bar.mpl, bar.elements, "consistent", extra));
}

TEST(CraigBampton, PreservesLowModesBetterAsCutoffGrows) {
  const Bar bar;
  const StructuralModel model = barModel(bar);
  ModalOptions full_options;
  full_options.max_modes = 6;
  const ModalResult full = computeModes(model, full_options);  // independent: the full model
  ASSERT_TRUE(full.ok());
  const std::vector<std::string> kept = {"aft", "aft+50", "aft+120", "nose"};
  double previous_error = 4.0;
  for (double cutoff_factor : {4.0, 8.0, 16.0}) {
    ReductionOptions options;
    options.cutoff_frequency_hz = cutoff_factor * 5.0 * bar.f1();
    const ReducedStructure r = reduceCraigBampton(model, kept, options);
    ASSERT_TRUE(r.ok()) << r.briefReport();
    EXPECT_EQ(r.model.dofLabels()[1], "aft+50");
    EXPECT_EQ(r.model.dofLabels()[4], "cb_mode_1");
    const ModalResult reduced = computeModes(r.model);
    ASSERT_TRUE(reduced.ok());
    EXPECT_EQ(reduced.rigidCount(), 1u);  // still free–free
    double worst = 0.0;
    for (Eigen::Index k = 1; k < 6; ++k) {
      const double relative =
          (reduced.frequency_hz(k) - full.frequency_hz(k)) / full.frequency_hz(k);
      EXPECT_GE(relative, -1e-9) << "Rayleigh-Ritz gives upper bounds, mode " << k;
      worst = std::max(worst, relative);
    }
    // Tolerance shrinking with the cut-off: 5% times (f_5 / f_cut)^2, and each doubling of the
    // cut-off must divide the error by at least 4 (observed: about 9).
    const double tolerance = 0.05 / (cutoff_factor * cutoff_factor);
    EXPECT_LT(worst, tolerance) << "cut-off factor " << cutoff_factor;
    EXPECT_LT(worst, previous_error / 4.0) << "cut-off factor " << cutoff_factor;
    previous_error = worst;
  }
}

TEST(CraigBamptonTest, KeptDofsStayPhysical) {
  const Bar bar;
  const StructuralModel model =
      barModel(bar, "  damping: {rayleigh: {alpha: 0.1, beta: 1.0e-5}}\n");
  ReductionOptions options;
  options.cutoff_frequency_hz = 30.0 * bar.f1();
  const ReducedStructure r = reduceCraigBampton(model, {"nose", "aft"}, options);
  ASSERT_TRUE(r.ok());
  const Eigen::Index n = model.size();
  ASSERT_EQ(r.transformation.rows(), n);
  // The boundary rows of T are unit rows: a reduced coordinate *is* the physical DOF.
  EXPECT_DOUBLE_EQ(r.transformation(model.dofIndex("nose"), 0), 1.0);
  EXPECT_DOUBLE_EQ(r.transformation.row(model.dofIndex("nose")).cwiseAbs().sum(), 1.0);
  EXPECT_EQ(r.boundary_dofs[1], model.dofIndex("aft"));
  // A rigid translation of the boundary is a rigid translation of everything (constraint modes).
  VectorXd q = VectorXd::Zero(r.model.size());
  q.head(2).setOnes();
  const VectorXd x = r.transformation * q;
  EXPECT_LT((x - VectorXd::Ones(n)).cwiseAbs().maxCoeff(), 1e-10);
  // Mass of the rigid motion is kept exactly; Rayleigh damping stays alpha M_r + beta K_r.
  const VectorXd Mq = r.model.M() * q;
  EXPECT_TRUE(testing::relativelyNear(q.dot(Mq), model.rigidBodyMass(), 1e-10));
  const MatrixXd expected_C = 0.1 * MatrixXd(r.model.M()) + 1.0e-5 * MatrixXd(r.model.K());
  EXPECT_TRUE(testing::matricesNear(MatrixXd(r.model.C()), expected_C, 1e-12,
                                    testing::Tolerance::kRelative));
}

TEST(CraigBamptonTest, SparseInteriorOnLargeModelWithModalDamping) {
  Bar bar;
  bar.elements = 2000;
  const StructuralModel model = barModel(bar, "  damping: {modal: 0.02}\n");
  EXPECT_FALSE(model.hasAssembledDamping());
  ReductionOptions options;
  options.cutoff_frequency_hz = 40.0 * bar.f1();
  const ReducedStructure r = reduceCraigBampton(model, {"aft", "aft+1000", "nose"}, options);
  ASSERT_TRUE(r.ok()) << r.briefReport();
  EXPECT_EQ(r.interior_modes.method_used, ModalMethod::kSparse);
  ASSERT_TRUE(r.model.hasAssembledDamping());
  // The reduced model's modal damping gives exactly 2 zeta omega on its own modes.
  const ModalResult modes = computeModes(r.model);
  const MatrixXd modal = modes.shapes.transpose() * MatrixXd(r.model.C()) * modes.shapes;
  VectorXd expected = 0.04 * modes.omega_rad_s;
  EXPECT_TRUE(testing::matricesNear(modal, MatrixXd(expected.asDiagonal()), 1e-9,
                                    testing::Tolerance::kRelative));
  // Its first modes approach the continuous bar's j a / 2L: reduction error at f_cut / f >= 10
  // (about 1e-4, see the convergence test) plus a mesh error (j pi h / L)^2 / 24 < 1e-6.
  for (int j = 1; j <= 4; ++j) {
    EXPECT_TRUE(testing::relativelyNear(modes.frequency_hz(j), j * bar.f1(), 2e-4)) << j;
  }
}

TEST(CraigBamptonTest, NoBoundaryIsModalTruncation) {
  const Bar bar;
  const StructuralModel model = barModel(bar);
  ReductionOptions options;
  options.cutoff_frequency_hz = 3.5 * bar.f1();
  const ReducedStructure r = reduceCraigBampton(model, {}, options);
  ASSERT_EQ(r.model.size(), 4);  // rigid + 3 elastic
  const ModalResult modes = computeModes(r.model);
  const ModalResult full = computeModes(model, ModalOptions{options.cutoff_frequency_hz});
  for (Eigen::Index k = 1; k < 4; ++k) {
    EXPECT_TRUE(testing::relativelyNear(modes.frequency_hz(k), full.frequency_hz(k), 1e-10));
  }
}

TEST(CraigBamptonTest, BadArguments) {
  const Bar bar;
  const StructuralModel model = barModel(bar);
  ReductionOptions options;
  EXPECT_THROW((void)reduceCraigBampton(model, {"aft"}, options), InputError);  // no cut-off
  options.cutoff_frequency_hz = 100.0;
  EXPECT_THROW((void)reduceCraigBampton(model, {"pmup"}, options), InputError);
  EXPECT_THROW((void)reduceCraigBampton(model, {"aft", "aft"}, options), InputError);
}

}  // namespace
}  // namespace lvstab::structure

namespace lvstab::structure {
namespace {

// keepInteriorModes is the reduction at a lower cut-off: the same M_r and K_r as a second
// reduction whose cut-off lies between the kept modes and the dropped ones.
TEST(CraigBamptonTest, KeepingFewerModesEqualsALowerCutoff) {
  const Bar bar;
  const StructuralModel model =
      barModel(bar, "  damping: {rayleigh: {alpha: 0.1, beta: 1.0e-5}}\n");
  const std::vector<std::string> kept = {"aft", "aft+120", "nose"};
  ReductionOptions fine;
  fine.cutoff_frequency_hz = 20.0 * bar.f1();
  const ReducedStructure r = reduceCraigBampton(model, kept, fine);
  ASSERT_TRUE(r.ok());
  constexpr Eigen::Index kKept = 3;
  ASSERT_GT(r.interior_modes.size(), kKept + 1);
  ReductionOptions coarse;
  coarse.cutoff_frequency_hz =
      0.5 * (r.interior_modes.frequency_hz(kKept - 1) + r.interior_modes.frequency_hz(kKept));
  const ReducedStructure direct = reduceCraigBampton(model, kept, coarse);
  const ReducedStructure subset = keepInteriorModes(r, kKept);
  ASSERT_EQ(direct.model.size(), 3 + kKept);
  ASSERT_EQ(subset.model.size(), direct.model.size());
  EXPECT_EQ(subset.model.dofLabels(), direct.model.dofLabels());
  EXPECT_EQ(subset.interior_modes.size(), kKept);
  EXPECT_EQ(subset.transformation.cols(), 3 + kKept);
  // Mode shapes are defined up to sign: compare the sign-independent parts, the boundary
  // blocks and the diagonals (unit masses, omega^2 stiffnesses).
  constexpr double kRounding = 1e-9;
  const MatrixXd Ms = MatrixXd(subset.model.M());
  const MatrixXd Md = MatrixXd(direct.model.M());
  const MatrixXd Ks = MatrixXd(subset.model.K());
  const MatrixXd Kd = MatrixXd(direct.model.K());
  EXPECT_TRUE(testing::matricesNear(MatrixXd(Ms.topLeftCorner(3, 3)),
                                    MatrixXd(Md.topLeftCorner(3, 3)), kRounding,
                                    testing::Tolerance::kRelative));
  EXPECT_TRUE(testing::matricesNear(MatrixXd(Ks.topLeftCorner(3, 3)),
                                    MatrixXd(Kd.topLeftCorner(3, 3)), kRounding,
                                    testing::Tolerance::kRelative));
  EXPECT_TRUE(testing::matricesNear(MatrixXd(Ks.diagonal()), MatrixXd(Kd.diagonal()), kRounding,
                                    testing::Tolerance::kRelative));
  const ModalResult a = computeModes(subset.model);
  const ModalResult b = computeModes(direct.model);
  for (Eigen::Index k = 1; k < a.size(); ++k) {
    EXPECT_TRUE(testing::relativelyNear(a.frequency_hz(k), b.frequency_hz(k), kRounding)) << k;
  }
}

// The estimate counts the modes the reduction keeps, before it allocates anything dense, and
// the reduction refuses above its memory limit with that estimate in the message.
TEST(CraigBamptonTest, MemoryIsEstimatedBeforeTheReductionAndALimitRefuses) {
  Bar bar;
  bar.elements = 2000;
  const StructuralModel model = barModel(bar);
  const std::vector<std::string> kept = {"aft", "aft+1000", "nose"};
  ReductionOptions options;
  options.cutoff_frequency_hz = 12.0 * bar.f1();
  const ReductionEstimate e = estimateCraigBampton(model, kept, options);
  const ReducedStructure r = reduceCraigBampton(model, kept, options);
  EXPECT_EQ(e.interior_modes, r.interior_modes.size());
  EXPECT_EQ(e.dofs, model.size());
  // At least T itself: n x (b + m) numbers of 8 bytes.
  EXPECT_GE(e.bytes, 8.0 * static_cast<double>(r.transformation.size()));
  options.min_interior_modes = 30;
  EXPECT_EQ(estimateCraigBampton(model, kept, options).interior_modes, 30);
  EXPECT_EQ(reduceCraigBampton(model, kept, options).interior_modes.size(), 30);
  options.min_interior_modes = 0;
  options.max_memory_bytes = 0.5 * e.bytes;
  try {
    (void)reduceCraigBampton(model, kept, options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find(fmt::format("{} DOFs and {} fixed-interface modes", model.size(),
                                    e.interior_modes)),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("GB"), std::string::npos) << what;
  }
}

// A long free–free chain keeps its rigid mode exactly: the constraint modes reproduce a
// uniform translation (Psi 1 = 1), whatever the condition number of K_ii.
TEST(CraigBamptonTest, ALongChainKeepsItsRigidModeExactly) {
  Bar bar;
  bar.elements = 100000;
  const StructuralModel model = barModel(bar);
  ReductionOptions options;
  options.cutoff_frequency_hz = 3.0 * bar.f1();
  const ReducedStructure r = reduceCraigBampton(model, {"aft", "aft+25000", "nose"}, options);
  ASSERT_TRUE(r.ok()) << r.briefReport();
  VectorXd q = VectorXd::Zero(r.model.size());
  q.head(3).setOnes();
  const VectorXd x = r.transformation * q;
  constexpr double kRounding = 1e-12;
  EXPECT_LT((x - VectorXd::Ones(model.size())).cwiseAbs().maxCoeff(), kRounding);
  // The reduced pencil's lowest eigenvalue is the rigid mode's 0: its omega is far below
  // the first elastic one's (the rounding of the solve, amplified by cond(K_ii) ~ 1e10, gave
  // 7e-4 rad/s, a growing root, on a 580,000-DOF bar before the correction).
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> pencil(MatrixXd(r.model.K()),
                                                                  MatrixXd(r.model.M()));
  const VectorXd eigenvalues = pencil.eigenvalues();
  const std::vector<double> lambda(eigenvalues.begin(), eigenvalues.end());
  ASSERT_GE(lambda.size(), 2u);
  constexpr double kRigidOverElastic = 1e-7;
  const double omega0 = std::sqrt(std::abs(lambda.front()));
  const double omega1 = std::sqrt(lambda.at(1));
  EXPECT_LT(omega0, kRigidOverElastic * omega1) << omega0 << " vs " << omega1;
}

}  // namespace
}  // namespace lvstab::structure
