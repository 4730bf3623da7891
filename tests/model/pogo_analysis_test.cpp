// pogo::analyze(vehicle): the `pogo:` section in the vehicle, overrides, the assembly of the
// coupled problem (coupling DOFs, Craig–Bampton reduction), and a vehicle built in code.
#include "lvstab/model/pogo_analysis.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bar_vehicle.h"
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
  EXPECT_EQ(defaults.pogo.reduction, ReductionChoice::kDefault);
  EXPECT_EQ(defaults.pogo.reduction_cutoff_hz, 0.0);
  const model::Vehicle set = model::loadVehicleText(
      std::string(kTwoNodes) + "pogo: {method: fast, fmax_hz: 40, reduction_cutoff_hz: 200}\n",
      "v.yaml");
  EXPECT_EQ(set.pogo.options.method, Method::kFast);
  EXPECT_EQ(set.pogo.options.band.fmax_hz, 40.0);
  EXPECT_EQ(set.pogo.reduction, ReductionChoice::kFixed);
  EXPECT_EQ(set.pogo.reduction_cutoff_hz, 200.0);
  const model::Vehicle automatic = model::loadVehicleText(
      std::string(kTwoNodes) + "pogo: {reduction_cutoff_hz: auto}\n", "v.yaml");
  EXPECT_EQ(automatic.pogo.reduction, ReductionChoice::kAuto);
  // Any other string is an error naming the field.
  try {
    (void)model::loadVehicleText(std::string(kTwoNodes) + "pogo: {reduction_cutoff_hz: most}\n",
                                 "v.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("pogo.reduction_cutoff_hz"));
  }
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
  EXPECT_EQ(v.coupling_dofs->forceDofs(), (std::vector<Eigen::Index>{0, 0, 1, 1}));
  EXPECT_EQ(v.coupling_dofs->velocityDofs(), (std::vector<Eigen::Index>{0, 1}));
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
  reduced.pogo.reduction = ReductionChoice::kFixed;
  reduced.pogo.reduction_cutoff_hz = kCutoffOverFmax * full.pogo.options.band.fmax_hz;
  const VehicleAnalysis a = analyze(full);
  const VehicleAnalysis b = analyze(reduced);
  EXPECT_TRUE(b.reduced);
  EXPECT_LT(b.coupled_dofs, a.coupled_dofs);
  // The problem kept is the one solved: the reduced one, with as many DOFs as reported.
  ASSERT_TRUE(a.problem && b.problem);
  EXPECT_EQ(a.problem->size(), full.structure->size());
  EXPECT_EQ(b.problem->size(), b.coupled_dofs);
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

/// The relative distance from s to the nearest of `roots`.
double nearestRelative(Complex s, const std::vector<Complex>& roots) {
  double best = std::numeric_limits<double>::infinity();
  for (const Complex& q : roots) best = std::min(best, std::abs(q - s) / std::abs(s));
  return best;
}

// Issue 17: a 10,000-DOF bar with the default feed line and no reduction key is reduced
// automatically, says how much the reduction moved its band roots, and those roots agree with
// a much finer reduction (30 x fmax instead of 3 x fmax) within that reported bound.
TEST(VehiclePogo, ATenThousandDofBarIsReducedAutomaticallyWithinItsReportedEffect) {
  const model::Vehicle bar =
      model::loadVehicleText(model::testing::barVehicleText(10000), "bar10000.yaml");
  const VehicleAnalysis a = analyze(bar);
  ASSERT_TRUE(a.reduced);
  EXPECT_TRUE(a.reduction.automatic);
  EXPECT_EQ(a.reduction.full_dofs, 10000);
  EXPECT_DOUBLE_EQ(a.reduction.cutoff_hz, kAutoCutoffOverFmax * a.result.options.band.fmax_hz);
  EXPECT_GE(a.reduction.interior_modes, kAutoMinInteriorModes);
  EXPECT_GE(a.reduction.check_interior_modes, 2 * a.reduction.interior_modes);
  ASSERT_TRUE(a.reduction.estimated());
  EXPECT_GT(a.reduction.effect, 0.0);
  ASSERT_EQ(a.result.status, PogoStatus::kOk) << a.result.fullReport();

  constexpr double kFinerCutoffOverFmax = 30.0;
  model::Vehicle finer = bar;
  finer.pogo.reduction = ReductionChoice::kFixed;
  finer.pogo.reduction_cutoff_hz = kFinerCutoffOverFmax * a.result.options.band.fmax_hz;
  const VehicleAnalysis f = analyze(finer);
  ASSERT_TRUE(f.reduced);
  EXPECT_FALSE(f.reduction.automatic);
  EXPECT_GT(f.reduction.interior_modes, 2 * a.reduction.interior_modes);
  const std::vector<Complex> reference = bandRoots(f.result);
  const std::vector<Complex> found = bandRoots(a.result);
  ASSERT_EQ(found.size(), reference.size()) << a.result.fullReport();
  for (const Complex& s : reference) EXPECT_LE(nearestRelative(s, found), a.reduction.effect);
}

// `auto` on a small structure: its band roots agree with the unreduced model's, the exact
// reference, within the reported effect. Small structures are not reduced by default.
TEST(VehiclePogo, AutoReductionOfASmallStructureStaysWithinItsReportedEffect) {
  const model::Vehicle full = example("stage1_60s.yaml");
  ASSERT_LE(full.structure->size(), kAutoReductionDofs);
  const VehicleAnalysis a = analyze(full);
  EXPECT_FALSE(a.reduced);
  EXPECT_FALSE(a.reduction.estimated());
  model::Vehicle automatic = full;
  automatic.pogo.reduction = ReductionChoice::kAuto;
  const VehicleAnalysis b = analyze(automatic);
  ASSERT_TRUE(b.reduced);
  EXPECT_TRUE(b.reduction.automatic);
  ASSERT_TRUE(b.reduction.estimated());
  const std::vector<Complex> exact = bandRoots(a.result);
  const std::vector<Complex> found = bandRoots(b.result);
  ASSERT_EQ(found.size(), exact.size()) << b.result.fullReport();
  // The truth may sit within rounding of the reduced roots when no mode is dropped.
  constexpr double kRounding = 1e-10;
  for (const Complex& s : exact)
    EXPECT_LE(nearestRelative(s, found), std::max(b.reduction.effect, kRounding));
}

// A hand-chosen cut-off just below a fixed-interface mode that matters (150 Hz on the 200-DOF
// bar; the tank-to-pump segment's first mode is near 157 Hz) moves the band roots by 0.56 %:
// the estimate sees it, and bounds the error against the unreduced model, the exact reference.
TEST(VehiclePogo, TheEstimateBoundsTheErrorOfAHandChosenCutoff) {
  const model::Vehicle bar = model::loadVehicleText(
      model::testing::barVehicleText(200, 6.0e10, "pogo: {reduction_cutoff_hz: 150}\n"),
      "bar200.yaml");
  model::Vehicle full = bar;
  full.pogo.reduction_cutoff_hz = 0.0;
  const VehicleAnalysis a = analyze(bar);
  const VehicleAnalysis exact = analyze(full);
  ASSERT_TRUE(a.reduced);
  ASSERT_FALSE(exact.reduced);
  ASSERT_TRUE(a.reduction.estimated());
  const std::vector<Complex> reference = bandRoots(exact.result);
  const std::vector<Complex> found = bandRoots(a.result);
  ASSERT_EQ(found.size(), reference.size()) << a.result.fullReport();
  double worst = 0.0;
  for (const Complex& s : reference) worst = std::max(worst, nearestRelative(s, found));
  constexpr double kKnownChange = 1e-3;  // the benchmark's 0.56 %, with margin
  EXPECT_GT(worst, kKnownChange);
  EXPECT_LE(worst, a.reduction.effect);
}

// Issue 18: memory is estimated before anything dense is allocated. No reduction of a
// structure above the dense solvers' limit, and a reduction whose modes would not fit in
// memory, are input errors naming the field, with the DOFs and the gigabytes.
TEST(VehiclePogo, AStructureTooLargeForWhatIsAskedIsRefusedWithTheEstimate) {
  const model::Vehicle unreduced = model::loadVehicleText(
      model::testing::barVehicleText(4000, 6.0e10, "pogo: {reduction_cutoff_hz: 0}\n"),
      "bar4000.yaml");
  try {
    (void)analyze(unreduced);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("bar4000.yaml: pogo.reduction_cutoff_hz"));
    EXPECT_THAT(e.what(), HasSubstr("4000 DOFs"));
    EXPECT_THAT(e.what(), HasSubstr("0.77 GB"));  // 6 dense 4000 x 4000 matrices of doubles
    EXPECT_THAT(e.what(), HasSubstr("reduction_cutoff_hz: auto"));
  }
  // A 580,000-DOF soft chain (thousands of modes below 150 Hz): the reduction would need tens
  // of GB. It ends at once with the estimate instead of std::bad_alloc after minutes.
  constexpr double kSoftEa = 1.0e5;  // wave speed 6.3 m/s: ~1900 modes below 150 Hz
  constexpr double kQuickSeconds = 60.0;
  const auto t0 = std::chrono::steady_clock::now();
  const model::Vehicle chain = model::loadVehicleText(
      "allow_implausible: true\n" +
          model::testing::barVehicleText(580000, kSoftEa, "pogo: {reduction_cutoff_hz: 150}\n"),
      "chain580000.yaml");
  try {
    (void)analyze(chain);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("chain580000.yaml: pogo.reduction_cutoff_hz"));
    EXPECT_THAT(e.what(), HasSubstr("580000 DOFs"));
    EXPECT_THAT(e.what(), HasSubstr("fixed-interface modes at or below the cut-off 150 Hz"));
    EXPECT_THAT(e.what(), HasSubstr("above the limit of 2.15 GB"));
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
            kQuickSeconds);
}

}  // namespace
}  // namespace lvstab::pogo
