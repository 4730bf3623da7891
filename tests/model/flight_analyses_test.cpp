// model::checkFlight (the per-time flight checks of `lvstab check`) and model::flightSweep (the
// loop analysis at every time of a sweep), each one library call. References: the flight
// reader's own error, and flight::analyze of each frozen time on its own.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "lvstab/flight/coupled_analysis.h"
#include "lvstab/flight/loop_analysis.h"
#include "lvstab/flight/time_response.h"
#include "lvstab/model/analyses.h"
#include "lvstab/model/flight_analyses.h"
#include "lvstab/model/vehicle.h"
#include "test_support.h"

namespace {

using namespace lvstab;

std::string exampleText(const std::string& example) {
  std::ifstream in(lvstab::testing::sourcePath("examples/" + example));
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(CheckFlight, AValidFlightModelPasses) {
  EXPECT_NO_THROW(model::checkFlight(
      model::loadVehicle(lvstab::testing::sourcePath("examples/flight_slosh_engine_frozen.yaml"))));
  EXPECT_NO_THROW(model::checkFlight(
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"))));
}

TEST(CheckFlight, AVehicleWithoutFlightSectionHasNothingToCheck) {
  EXPECT_NO_THROW(model::checkFlight(
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"))));
}

TEST(CheckFlight, TheGimbalForwardOfTheCgIsAnInputError) {
  // Read without error (the file is valid field by field); the frozen plane is not.
  std::string text = exampleText("flight_slosh_engine_frozen.yaml");
  const std::string from = "gimbal_station: 0.0";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, from.size(), "gimbal_station: 25.0");
  const model::Vehicle vehicle = model::loadVehicleText(text, "gimbal_forward.yaml");
  try {
    model::checkFlight(vehicle);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the gimbal must be aft of the CG"), std::string::npos)
        << e.what();
  }
}

TEST(CheckFlight, FewerThanTwoTimesIsAnInputError) {
  const model::Vehicle vehicle =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  EXPECT_THROW(model::checkFlight(vehicle, 1), InputError);
}

TEST(FlightSweep, EachTimeIsTheAnalysisOfThatFrozenTimeAlone) {
  // The workspace shared by the sweep changes the work, not the results: bit for bit.
  const model::Vehicle vehicle =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  const flight::PlaneModel& plane = model::flightPlane(vehicle, "");
  const std::vector<double> times = {20.0, 70.0, 120.0};
  const std::vector<flight::LoopAnalysis> sweep = model::flightSweep(plane, times);
  ASSERT_EQ(sweep.size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const flight::LoopAnalysis alone = flight::analyze(flight::evaluate(plane, times[i]));
    EXPECT_EQ(sweep[i].time_s, alone.time_s);
    EXPECT_EQ(sweep[i].closed_loop_stable, alone.closed_loop_stable);
    EXPECT_EQ(sweep[i].rigid_gain_margin_db, alone.rigid_gain_margin_db);
    EXPECT_EQ(sweep[i].rigid_phase_margin_deg, alone.rigid_phase_margin_deg);
    EXPECT_EQ(sweep[i].delay_margin_s, alone.delay_margin_s);
    ASSERT_EQ(sweep[i].closed_loop_poles.size(), alone.closed_loop_poles.size());
  }
}

TEST(FlightSweep, InvalidOptionsAreAnInputError) {
  const model::Vehicle vehicle =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  flight::AnalysisOptions options;
  options.points = 1;
  EXPECT_THROW(model::flightSweep(model::flightPlane(vehicle, ""), {70.0}, options), InputError);
}

}  // namespace

namespace {

/// The pieces of a flight analysis the tests compare (the same deterministic computation
/// run twice gives the same numbers exactly).
void expectSameAnalysis(const flight::LoopAnalysis& a, const flight::LoopAnalysis& b) {
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.closed_loop_stable, b.closed_loop_stable);
  ASSERT_EQ(a.closed_loop_poles.size(), b.closed_loop_poles.size());
  for (std::size_t i = 0; i < a.closed_loop_poles.size(); ++i) {
    EXPECT_EQ(a.closed_loop_poles[i].s, b.closed_loop_poles[i].s);
  }
  EXPECT_EQ(a.rigid_gain_margin_db, b.rigid_gain_margin_db);
  EXPECT_EQ(a.frequency_response.size(), b.frequency_response.size());
}

const flight::PlaneModel& pitchOf(const model::Vehicle& v) { return model::flightPlane(v, ""); }

}  // namespace

TEST(FlightAtTime, IsTheAnalysisAndTheResponsesOfThatFrozenTime) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  constexpr double kTimeS = 70.0;
  flight::ResponseOptions ropt;
  ropt.duration_s = 2.0;
  const model::PlaneAtTime at = model::flightAtTime(pitchOf(v), kTimeS, {}, ropt);
  const flight::FrozenPlane frozen = flight::evaluate(pitchOf(v), kTimeS);
  expectSameAnalysis(at.analysis, flight::analyze(frozen));
  ASSERT_EQ(at.responses.size(), model::kResponseInputs.size());
  for (std::size_t k = 0; k < at.responses.size(); ++k) {
    EXPECT_EQ(at.responses[k].input, model::kResponseInputs[k]);
    ASSERT_TRUE(at.responses[k].response);
    const flight::TimeResponse alone = flight::simulate(frozen, model::kResponseInputs[k], ropt);
    EXPECT_EQ(at.responses[k].response->peak("theta_rad"), alone.peak("theta_rad"));
    EXPECT_EQ(at.responses[k].response->samples.rows(), alone.samples.rows());
  }
}

TEST(FlightAtTime, WithoutResponseOptionsThereAreNoResponses) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  EXPECT_TRUE(model::flightAtTime(pitchOf(v), 70.0).responses.empty());
}

TEST(FlightAtTime, AtVelocityZeroTheWindInputsAreSkipped) {
  // greensite_lv's velocity table starts at 0 m/s at lift-off.
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  flight::ResponseOptions ropt;
  ropt.duration_s = 1.0;
  const model::PlaneAtTime at = model::flightAtTime(pitchOf(v), 0.0, {}, ropt);
  ASSERT_EQ(at.frozen.velocity_m_s, 0.0);
  ASSERT_EQ(at.responses.size(), 3U);
  EXPECT_TRUE(at.responses[0].response);   // the attitude step
  EXPECT_FALSE(at.responses[1].response);  // gust
  EXPECT_FALSE(at.responses[2].response);  // shear
}

TEST(FlightAtTime, InvalidResponseOptionsAreAnInputError) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/greensite_lv.yaml"));
  flight::ResponseOptions ropt;
  ropt.duration_s = -1.0;
  EXPECT_THROW((void)model::flightAtTime(pitchOf(v), 70.0, {}, ropt), InputError);
}

TEST(CoupledFlight, TheSweepIsTheAnalysisOfEachFrozenTimeAlone) {
  const model::Vehicle v =
      model::loadVehicle(lvstab::testing::sourcePath("examples/flight_coupled.yaml"));
  ASSERT_TRUE(v.flight && v.flight->coupled);
  const std::vector<double> times = {10.0, 50.0};
  const std::vector<model::CoupledAtTime> sweep = model::coupledFlightSweep(*v.flight, times);
  ASSERT_EQ(sweep.size(), times.size());
  for (std::size_t i = 0; i < times.size(); ++i) {
    const flight::CoupledAnalysis alone =
        flight::analyzeCoupled(flight::evaluateCoupled(*v.flight, times[i]));
    ASSERT_EQ(sweep[i].analysis.loops.size(), alone.loops.size());
    for (std::size_t l = 0; l < alone.loops.size(); ++l) {
      expectSameAnalysis(sweep[i].analysis.loops[l].analysis, alone.loops[l].analysis);
    }
    EXPECT_TRUE(sweep[i].responses.empty());
  }
  flight::ResponseOptions ropt;
  ropt.duration_s = 1.0;
  const model::CoupledAtTime at = model::coupledFlightAtTime(*v.flight, times[0], {}, ropt);
  ASSERT_EQ(at.responses.size(), 3U);
  const flight::TimeResponse step =
      flight::simulateCoupled(at.frozen, flight::ResponseInput::kAttitudeStep, ropt);
  ASSERT_TRUE(at.responses[0].response);
  EXPECT_EQ(at.responses[0].response->peak("roll_phi_rad"), step.peak("roll_phi_rad"));
}
