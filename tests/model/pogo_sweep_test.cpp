// pogo::analyzeSweep (lvstab/model/pogo_sweep.h): the sweep of a vehicle along the flight as
// one library call. References: the one-time analysis pogo::analyze of the vehicle at each
// time (the sweep's warm start changes the work, not the roots, pogo/sweep.h), and the
// options the overrides ask for.
#include <algorithm>
#include <complex>
#include <vector>

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/pogo_sweep.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/sweep.h"
#include "test_support.h"

namespace lvstab::pogo {
namespace {

/// Band roots of the sweep and of the one-time analysis agree to this, relative to |s|: both
/// are Newton-converged to RefineOptions::tolerance (1e-12) on the same exact det T.
constexpr double kRootAgreement = 1e-9;

std::vector<Complex> bandRoots(const PogoResult& r) {
  std::vector<Complex> out;
  for (const Root& root : r.roots)
    if (root.kind == RootKind::kBand) out.push_back(root.s);
  return out;
}

/// Every band root of `a` has one of `b` within kRootAgreement |s|, and the counts match.
void expectSameBandRoots(const PogoResult& a, const PogoResult& b, double time_s) {
  const std::vector<Complex> ra = bandRoots(a);
  const std::vector<Complex> rb = bandRoots(b);
  ASSERT_EQ(ra.size(), rb.size()) << "t = " << time_s;
  for (const Complex s : ra) {
    double nearest = 1e300;
    for (const Complex t : rb) nearest = std::min(nearest, std::abs(s - t));
    EXPECT_LE(nearest, kRootAgreement * std::abs(s)) << "t = " << time_s << ", s = " << s;
  }
}

TEST(AnalyzeSweep, EachTimeHasTheRootsOfTheOneTimeAnalysisOfTheVehicleThen) {
  const model::ScheduledVehicle vehicle =
      model::ScheduledVehicle::load(testing::sourcePath("examples/stage1_pogo_sweep.yaml"));
  const std::vector<double> times = {0.0, 70.0, 140.0};
  const VehicleSweep sweep = analyzeSweep(vehicle, times);
  ASSERT_EQ(sweep.result.steps.size(), times.size());
  EXPECT_EQ(sweep.options.method, Method::kExact);
  EXPECT_EQ(sweep.name, vehicle.at(0.0).name);
  for (std::size_t k = 0; k < times.size(); ++k) {
    EXPECT_EQ(sweep.result.steps[k].time_s, times[k]);
    Overrides exact;
    exact.method = Method::kExact;
    const VehicleAnalysis once = analyze(vehicle.at(times[k]), exact);
    expectSameBandRoots(sweep.result.steps[k].result, once.result, times[k]);
  }
}

TEST(AnalyzeSweep, AVehicleThatDoesNotChangeHasTheSameRootsAtEveryTime) {
  const model::Vehicle vehicle =
      model::loadVehicle(testing::sourcePath("examples/stage1_60s.yaml"));
  Overrides overrides;
  overrides.fmax_hz = 40.0;
  const VehicleSweep sweep = analyzeSweep(vehicle, {0.0, 1.0}, overrides);
  EXPECT_EQ(sweep.options.band.fmax_hz, 40.0);
  ASSERT_EQ(sweep.result.steps.size(), 2u);
  overrides.method = Method::kExact;
  const VehicleAnalysis once = analyze(vehicle, overrides);
  for (const SweepStep& step : sweep.result.steps) {
    expectSameBandRoots(step.result, once.result, step.time_s);
  }
  // R cannot change: the second time is continued from the first (SweepOptions::
  // constant_impedance), its fast method not run again.
  EXPECT_EQ(sweep.result.continued_steps, 1);
  ASSERT_TRUE(sweep.result.steps[1].result.fast);
  EXPECT_TRUE(sweep.result.steps[1].result.fast->continued);
}

// A scheduled propulsion section moves R: no time is continued; every time runs the fast
// method (its fit, its eigenvalues) as a one-time analysis would.
TEST(AnalyzeSweep, AScheduledFeedSystemIsNeverContinued) {
  const model::ScheduledVehicle vehicle =
      model::ScheduledVehicle::load(testing::sourcePath("examples/stage1_pogo_sweep.yaml"));
  const VehicleSweep sweep = analyzeSweep(vehicle, {0.0, 10.0, 20.0});
  EXPECT_EQ(sweep.result.continued_steps, 0);
  for (const SweepStep& step : sweep.result.steps) {
    ASSERT_TRUE(step.result.fast);
    EXPECT_FALSE(step.result.fast->continued);
  }
}

TEST(AnalyzeSweep, OnlyTheExactMethodAndValidTimes) {
  const model::Vehicle vehicle =
      model::loadVehicle(testing::sourcePath("examples/stage1_60s.yaml"));
  Overrides fast;
  fast.method = Method::kFast;
  EXPECT_THROW(analyzeSweep(vehicle, {0.0}, fast), InputError);
  EXPECT_THROW(analyzeSweep(vehicle, {}), InputError);
  EXPECT_THROW(analyzeSweep(vehicle, {1.0, 0.0}), InputError);
}

}  // namespace
}  // namespace lvstab::pogo
