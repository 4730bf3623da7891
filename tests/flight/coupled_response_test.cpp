// Time responses of the coupled three-axis closed loop (simulateCoupled): with zero couplings
// each plane's columns are the decoupled plane's simulate() to 1e-9, a roll step alone leaves
// the planes at rest, and the roll attitude settles on its command (final value theorem: the
// roll axis integrates the control moment, so phi -> phi_c for any stable roll loop).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "flight_test_support.h"
#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/time_response.h"
#include "test_support.h"

namespace lvstab::flight {
namespace {

/// Column agreement, relative to the column's peak (with an absolute floor for columns at 0).
constexpr double kResponseRelative = 1e-9;
constexpr double kResponseAbsolute = 1e-15;
constexpr double kFinalValueRelative = 1e-6;

FlightModel loadCoupledExample() {
  const std::unique_ptr<io::Document> doc =
      model::openVehicleFile(lvstab::testing::sourcePath("examples/flight_coupled.yaml"));
  const std::optional<FlightModel> m = readFlight(doc->root().child("flight"));
  doc->throwIfProblems();
  return *m;
}

FrozenCoupled uncoupled(double time_s) {
  FrozenCoupled f = evaluateCoupled(loadCoupledExample(), time_s);
  f.couplings = CouplingTerms{};
  return f;
}

Eigen::Index columnOf(const TimeResponse& r, const std::string& name) {
  for (std::size_t k = 0; k < r.columns.size(); ++k) {
    if (r.columns[k] == name) return static_cast<Eigen::Index>(k);
  }
  ADD_FAILURE() << "no column " << name;
  return 0;
}

/// Every column of the plane's response against the coupled response's `prefix` columns.
void expectPlaneColumns(const TimeResponse& plane, const TimeResponse& coupled,
                        const std::string& prefix) {
  ASSERT_EQ(plane.samples.rows(), coupled.samples.rows());
  for (std::size_t k = 1; k < plane.columns.size(); ++k) {
    const Eigen::Index j = columnOf(coupled, prefix + plane.columns[k]);
    const Eigen::VectorXd a = plane.samples.col(static_cast<Eigen::Index>(k));
    const Eigen::VectorXd b = coupled.samples.col(j);
    const double scale = a.cwiseAbs().maxCoeff();
    EXPECT_LE((a - b).cwiseAbs().maxCoeff(), kResponseRelative * scale + kResponseAbsolute)
        << prefix << plane.columns[k] << " (peak " << scale << ")";
  }
}

TEST(CoupledResponse, ZeroCouplingsGiveEachPlanesResponse) {
  const FrozenCoupled f = uncoupled(60.0);
  ResponseOptions options;
  options.duration_s = 5.0;
  options.step_s = 2e-3;
  for (ResponseInput input :
       {ResponseInput::kAttitudeStep, ResponseInput::kGust, ResponseInput::kShear}) {
    const TimeResponse c = simulateCoupled(f, input, options);
    ASSERT_FALSE(c.diverged) << responseInputName(input);
    expectPlaneColumns(simulate(f.pitch, input, options), c, "pitch_");
    expectPlaneColumns(simulate(f.yaw, input, options), c, "yaw_");
    EXPECT_GT(c.peak("pitch_theta_rad"), 0.0);
  }
}

TEST(CoupledResponse, ARollStepAloneSettlesOnItsCommandAndLeavesUncoupledPlanesAtRest) {
  const FrozenCoupled f = uncoupled(60.0);
  ResponseOptions options;
  options.duration_s = 30.0;
  options.step_s = 5e-3;
  const TimeResponse r =
      simulateCoupled(f, ResponseInput::kAttitudeStep, options, {false, false, true});
  ASSERT_FALSE(r.diverged);
  const Eigen::Index last = r.samples.rows() - 1;
  EXPECT_NEAR(r.samples(last, columnOf(r, "roll_phi_rad")), options.attitude_step_rad,
              kFinalValueRelative * options.attitude_step_rad);
  EXPECT_NEAR(r.samples(last, columnOf(r, "roll_delta_rad")), 0.0,
              kFinalValueRelative * options.attitude_step_rad);
  EXPECT_EQ(r.peak("pitch_theta_rad"), 0.0);
  EXPECT_EQ(r.peak("yaw_theta_rad"), 0.0);
}

TEST(CoupledResponse, CouplingsCarryARollStepIntoThePlanes) {
  const FrozenCoupled f = evaluateCoupled(loadCoupledExample(), 60.0);
  ASSERT_NE(f.couplings.i_yz_kg_m2, 0.0);
  ResponseOptions options;
  options.duration_s = 5.0;
  const TimeResponse r =
      simulateCoupled(f, ResponseInput::kAttitudeStep, options, {false, false, true});
  ASSERT_FALSE(r.diverged);
  EXPECT_GT(r.peak("pitch_theta_rad") + r.peak("yaw_theta_rad"), 0.0);
}

TEST(CoupledResponse, AnUnstableRollLoopStopsTheSimulationWhenPhiPassesTenRadians) {
  FrozenCoupled f = uncoupled(60.0);
  f.roll.k_phi = -f.roll.k_phi;  // positive feedback: phi grows as e^{sqrt(M k / I) t}
  ResponseOptions options;
  options.duration_s = 20.0;
  const TimeResponse r =
      simulateCoupled(f, ResponseInput::kAttitudeStep, options, {false, false, true});
  ASSERT_TRUE(r.diverged);
  EXPECT_LT(r.stop_time_s, options.duration_s);
  const Eigen::Index last = r.samples.rows() - 1;
  EXPECT_EQ(r.samples(last, 0), r.stop_time_s);
  EXPECT_GT(std::abs(r.samples(last, columnOf(r, "roll_phi_rad"))), 10.0);
  EXPECT_LE(std::abs(r.samples(last - 1, columnOf(r, "roll_phi_rad"))), 10.0);
}

TEST(CoupledResponse, WindNeedsAVelocityInBothPlanes) {
  FrozenCoupled f = uncoupled(60.0);
  f.yaw.velocity_m_s = 0.0;
  EXPECT_THROW((void)simulateCoupled(f, ResponseInput::kGust), InputError);
}

}  // namespace
}  // namespace lvstab::flight
