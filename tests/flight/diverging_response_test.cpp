// A closed loop that is unstable: its time responses stop where they diverge (status and stop
// time), never overflow, and grow at the rate of the closed loop's most unstable pole.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "lvstab/flight/loop_analysis.h"
#include "lvstab/flight/time_response.h"
#include "lvstab/model/analyses.h"
#include "lvstab/model/vehicle.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

/// The slosh-free example with no attitude feedback: the aerodynamically unstable airframe
/// diverges.
model::Vehicle withoutAttitudeGain() {
  std::ifstream in(testing::sourcePath("examples/flight_slosh_engine_frozen.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "    k_theta: 1.2";
  yaml.replace(yaml.find(key), key.size(), "    k_theta: 0.0");
  return model::loadVehicleText(yaml, "no_attitude_gain.yaml");
}

TEST(DivergingResponse, StopsWhereItDivergesAtTheUnstablePoleRate) {
  const model::Vehicle v = withoutAttitudeGain();
  const FrozenPlane frozen = evaluate(model::flightPlane(v, ""), 0.0);
  const LoopAnalysis loop = analyze(frozen, AnalysisOptions{});
  ASSERT_FALSE(loop.closed_loop_stable);
  double sigma_max = -1.0;
  for (const Pole& p : loop.closed_loop_poles) sigma_max = std::max(sigma_max, p.s.real());
  ASSERT_GT(sigma_max, 0.0);

  ResponseOptions options;
  options.duration_s = 1000.0;
  const TimeResponse r = simulate(frozen, ResponseInput::kGust, options);
  ASSERT_TRUE(r.diverged);
  EXPECT_LT(r.stop_time_s, options.duration_s);
  EXPECT_TRUE(r.samples.allFinite());
  const Eigen::Index last = r.samples.rows() - 1;
  EXPECT_DOUBLE_EQ(r.samples(last, 0), r.stop_time_s);
  constexpr double kDivergedAngleRad = 10.0;  // documented in time_response.h
  EXPECT_GT(std::max(std::abs(r.samples(last, 1)), std::abs(r.samples(last, 3))),
            kDivergedAngleRad);
  // Late in the divergence the dominant pole governs: ln|theta| grows at sigma_max.
  constexpr double kWindowS = 5.0;
  const Eigen::Index back = static_cast<Eigen::Index>(std::llround(kWindowS / options.step_s));
  ASSERT_GT(last, back);
  const double rate = std::log(std::abs(r.samples(last, 1)) / std::abs(r.samples(last - back, 1))) /
                      (r.samples(last, 0) - r.samples(last - back, 0));
  constexpr double kRateTolerance = 0.02;  // relative; other modes decayed long before
  EXPECT_NEAR(rate, sigma_max, kRateTolerance * sigma_max);
}

TEST(DivergingResponse, AStableLoopRunsItsWholeDuration) {
  const model::Vehicle v =
      model::loadVehicle(testing::sourcePath("examples/flight_slosh_engine_frozen.yaml"));
  const FrozenPlane frozen = evaluate(model::flightPlane(v, ""), 0.0);
  ResponseOptions options;
  options.duration_s = 20.0;
  const TimeResponse r = simulate(frozen, ResponseInput::kAttitudeStep, options);
  EXPECT_FALSE(r.diverged);
  EXPECT_DOUBLE_EQ(r.stop_time_s, 20.0);
}

}  // namespace
}  // namespace lvstab::flight
