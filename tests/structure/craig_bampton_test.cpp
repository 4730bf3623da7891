// Craig–Bampton reduction keeps the low modes of the full model and the kept DOFs physical.
#include "lvstab/structure/craig_bampton.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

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
