// pogo::analyze(vehicle): the `pogo:` section in the vehicle, overrides, the assembly of the
// coupled problem (coupling DOFs, Craig–Bampton reduction), and a vehicle built in code.
#include "lvstab/model/pogo_analysis.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "lvstab/model/vehicle.h"
#include "test_support.h"
#include "two_node_vehicle.h"

namespace lvstab::pogo {
namespace {

using ::testing::HasSubstr;

// The reduced model keeps every band root of the full one to this relative accuracy when the
// fixed-interface modes up to kCutoffOverFmax x fmax are kept (the rest is quasi-static).
constexpr double kReductionAccuracy = 1e-3;
constexpr double kCutoffOverFmax = 3.0;

model::Vehicle example(const std::string& name) {
  return model::loadVehicle(lvstab::testing::sourcePath("examples/" + name));
}

std::vector<Complex> bandRoots(const PogoResult& r) {
  std::vector<Complex> out;
  for (const Root& root : r.roots) {
    if (root.kind == RootKind::kBand) out.push_back(root.s);
  }
  return out;
}

const char* const kTwoNodes = model::kTwoNodeVehicle;

TEST(VehiclePogo, ThePogoSectionIsReadIntoTheVehicle) {
  const model::Vehicle defaults = model::loadVehicleText(kTwoNodes, "v.yaml");
  EXPECT_EQ(defaults.source, "v.yaml");
  EXPECT_EQ(defaults.pogo.options.method, Method::kExact);
  EXPECT_EQ(defaults.pogo.reduction_cutoff_hz, 0.0);
  const model::Vehicle set = model::loadVehicleText(
      std::string(kTwoNodes) + "pogo: {method: fast, fmax_hz: 40, reduction_cutoff_hz: 200}\n",
      "v.yaml");
  EXPECT_EQ(set.pogo.options.method, Method::kFast);
  EXPECT_EQ(set.pogo.options.band.fmax_hz, 40.0);
  EXPECT_EQ(set.pogo.reduction_cutoff_hz, 200.0);
}

TEST(VehiclePogo, ABadPogoFieldIsReportedWithItsPath) {
  try {
    (void)model::loadVehicleText(std::string(kTwoNodes) + "pogo: {method: fastest}\n", "v.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("v.yaml:17:"));
    EXPECT_THAT(e.what(), HasSubstr("pogo.method: expected one of"));
  }
}

TEST(VehiclePogo, CouplingDofsAreTheTankPumpAndChamberNodes) {
  const model::Vehicle v = model::loadVehicleText(kTwoNodes, "v.yaml");
  ASSERT_TRUE(v.coupling_dofs);
  EXPECT_EQ(*v.coupling_dofs, (CouplingDofs{0, 1, 1}));
  EXPECT_EQ(v.coupling_dofs->forceDofs(), (std::array<Eigen::Index, 4>{0, 0, 1, 1}));
  EXPECT_EQ(v.coupling_dofs->velocityDofs(), (std::array<Eigen::Index, 2>{0, 1}));
  const CoupledProblem problem = coupledProblem(v);
  EXPECT_EQ(problem.dofs(), *v.coupling_dofs);
}

TEST(VehiclePogo, OverridesReplaceTheFileSettings) {
  const model::Vehicle v = model::loadVehicleText(
      std::string(kTwoNodes) + "pogo: {method: fast, fmin_hz: 2, fmax_hz: 40}\n", "v.yaml");
  Overrides o;
  o.method = Method::kExact;
  o.fmax_hz = 50.0;
  const PogoOptions options = resolveOptions(v, o);
  EXPECT_EQ(options.method, Method::kExact);
  EXPECT_EQ(options.band.fmin_hz, 2.0);
  EXPECT_EQ(options.band.fmax_hz, 50.0);
  o.fmin_hz = 60.0;
  EXPECT_THROW((void)resolveOptions(v, o), InputError);
}

TEST(VehiclePogo, NeedsAStructureAndAPropulsion) {
  model::Vehicle v;
  v.source = "built in code";
  try {
    (void)analyze(v);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "built in code: a POGO analysis needs the 'structure' and 'propulsion' sections");
  }
}

TEST(VehiclePogo, AVehicleBuiltInCodeIsAnalyzedLikeTheFile) {
  const model::Vehicle file = example("stage1_60s.yaml");
  model::Vehicle code;
  code.structure = file.structure;
  code.propulsion = file.propulsion;
  code.pogo = file.pogo;
  const VehicleAnalysis a = analyze(file);
  const VehicleAnalysis b = analyze(code);
  EXPECT_EQ(a.coupled_dofs, 10);
  EXPECT_FALSE(a.reduced);
  EXPECT_EQ(bandRoots(a.result), bandRoots(b.result));
  EXPECT_GE(bandRoots(a.result).size(), 4U);
}

TEST(VehiclePogo, CraigBamptonReductionKeepsTheBandRoots) {
  const model::Vehicle full = example("stage1_60s.yaml");
  model::Vehicle reduced = full;
  reduced.pogo.reduction_cutoff_hz = kCutoffOverFmax * full.pogo.options.band.fmax_hz;
  const VehicleAnalysis a = analyze(full);
  const VehicleAnalysis b = analyze(reduced);
  EXPECT_TRUE(b.reduced);
  EXPECT_LT(b.coupled_dofs, a.coupled_dofs);
  const std::vector<Complex> expected = bandRoots(a.result);
  const std::vector<Complex> found = bandRoots(b.result);
  ASSERT_EQ(found.size(), expected.size()) << b.result.fullReport();
  for (const Complex& s : expected) {
    const auto nearest = std::min_element(found.begin(), found.end(), [&](Complex x, Complex y) {
      return std::abs(x - s) < std::abs(y - s);
    });
    EXPECT_TRUE(lvstab::testing::relativelyNear(*nearest, s, kReductionAccuracy));
  }
}

}  // namespace
}  // namespace lvstab::pogo
