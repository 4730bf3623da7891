// model::checkFlight (the per-time flight checks of `lvstab check`) and model::flightSweep (the
// loop analysis at every time of a sweep), each one library call. References: the flight
// reader's own error, and flight::analyze of each frozen time on its own.
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "lvstab/flight/loop_analysis.h"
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
