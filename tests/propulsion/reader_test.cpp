// Tests of readPropulsion: every bad input gives a message with the file, the field path,
// what was expected and what was found.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <fmt/format.h>

#include "lvstab/core/numeric.h"

#include "lvstab/io/diagnostics.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/propulsion/reader.h"
#include "test_support.h"

namespace lvstab::propulsion {
namespace {

using ::testing::HasSubstr;

const char* const kGood = R"(
propulsion:
  density: 1140.0
  engines: 4
  tank: {node: lox_tank_bottom, liquid_height: 10.5, area: 9.1, outlet_area: 0.13}
  feedline:
    - {type: line, length: 12.0, area: 0.13, wave_speed: 900.0, resistance: 1.5e5, segments: 4}
    - {type: junction, branches: 4}
    - {type: line, length: 3.0, area: 0.03, wave_speed: 1050.0, resistance: 6.0e5}
    - {type: accumulator, compliance: 5.0e-8, inertance: 1.5e4, resistance: 8.0e5}
    - {type: pump, node: lox_pump, inlet_area: 0.03, cavitation_compliance: 1.0e-8, gain: 1.1,
       resistance: 2.5e6, inertance: 5.0e4, steady_flow: 0.14}
    - {type: line, length: 2.0, area: 0.02, wave_speed: 1100.0, resistance: 1.2e7}
  chamber: {node: engine_mount, cstar: 1780.0, throat_area: 0.07, thrust_coefficient: 1.8,
            time_lag: 0.002, delay: 0.0}
)";

// Reads `text`; returns the error message ("" when the model was accepted).
std::string readError(const std::string& text, const std::vector<std::string>* nodes = nullptr) {
  try {
    const std::unique_ptr<io::Document> doc = model::openVehicleText(text, "model.yaml");
    const std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nodes);
    doc->throwIfProblems();
    if (!feed) return "nullopt without a problem";
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test bug: '" + from + "' not found");
  return text.replace(at, from.size(), to);
}

TEST(PropulsionReader, AcceptsTheIssueExample) {
  EXPECT_EQ(readError(kGood), "");
  const std::vector<std::string> nodes = {"lox_tank_bottom", "lox_pump", "engine_mount"};
  EXPECT_EQ(readError(kGood, &nodes), "");
}

// kinematics: relative (default) or seed; node: on an element names any structural node.
TEST(PropulsionReader, KinematicsAndElementNodes) {
  const auto read = [](const std::string& text) {
    const std::unique_ptr<io::Document> doc = model::openVehicleText(text, "model.yaml");
    std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nullptr);
    doc->throwIfProblems();
    return std::move(*feed);
  };
  EXPECT_EQ(read(kGood).kinematics(), Kinematics::kRelative);
  EXPECT_EQ(
      read(replace(kGood, "  engines: 4\n", "  engines: 4\n  kinematics: seed\n")).kinematics(),
      Kinematics::kSeed);
  const std::string bad_choice =
      readError(replace(kGood, "  engines: 4\n", "  engines: 4\n  kinematics: absolute\n"));
  EXPECT_THAT(bad_choice, HasSubstr("propulsion.kinematics: expected one of 'relative', 'seed'"));
  const std::string moved =
      replace(kGood, "{type: line, length: 3.0,", "{type: line, node: lox_pump, length: 3.0,");
  const FeedSystem feed = read(moved);
  EXPECT_EQ(feed.elementNode(0), "lox_tank_bottom");
  EXPECT_EQ(feed.elementNode(2), "lox_pump");
  EXPECT_EQ(feed.elementMotion(2).joint_area, 0.03);
  // A third node adds a velocity column; a node the structure does not have is an error at
  // the field, with the structure's nodes listed.
  const std::string third = replace(kGood, "{type: junction, branches: 4}",
                                    "{type: junction, node: aft_skirt, branches: 4}");
  const FeedSystem with_third = read(third);
  EXPECT_EQ(with_third.velocityNodes(),
            (std::vector<std::string>{"lox_tank_bottom", "lox_pump", "aft_skirt"}));
  EXPECT_EQ(with_third.elementNode(1), "aft_skirt");
  const std::vector<std::string> nodes = {"lox_tank_bottom", "lox_pump", "engine_mount"};
  const std::string bad_node = readError(third, &nodes);
  EXPECT_THAT(bad_node, HasSubstr("model.yaml:8:"));
  EXPECT_THAT(bad_node, HasSubstr("propulsion.feedline[1].node: node 'aft_skirt' does not exist "
                                  "in the structure (nodes: lox_tank_bottom, lox_pump, "
                                  "engine_mount)"));
}

TEST(PropulsionReader, UnknownElementTypeListsTheAllowedOnes) {
  const std::string e = readError(replace(kGood, "{type: junction,", "{type: manifold,"));
  EXPECT_THAT(e, HasSubstr("model.yaml:8:"));
  EXPECT_THAT(e, HasSubstr("propulsion.feedline[1].type: expected one of 'line', "
                           "'distributed_line', 'compliance', 'accumulator', 'junction', "
                           "'pump', 'measured'"));
  EXPECT_THAT(e, HasSubstr("manifold"));
}

TEST(PropulsionReader, MissingPumpOrChamber) {
  const std::string no_pump = readError(
      replace(kGood,
              "    - {type: pump, node: lox_pump, inlet_area: 0.03, cavitation_compliance: 1.0e-8, "
              "gain: 1.1,\n       resistance: 2.5e6, inertance: 5.0e4, steady_flow: 0.14}\n",
              ""));
  EXPECT_THAT(no_pump, HasSubstr("propulsion.feedline: no pump element"));
  const std::string no_chamber = readError(
      replace(kGood, "  chamber: {node: engine_mount,", "  chamber_x: {node: engine_mount,"));
  EXPECT_THAT(no_chamber, HasSubstr("propulsion.chamber: missing required field 'chamber'"));
  EXPECT_THAT(no_chamber, HasSubstr("unknown key 'chamber_x'"));
}

TEST(PropulsionReader, NodeThatIsNotInTheStructure) {
  const std::vector<std::string> nodes = {"lox_tank_bottom", "engine_mount"};
  const std::string e = readError(kGood, &nodes);
  EXPECT_THAT(e, HasSubstr("propulsion.feedline[4].node: node 'lox_pump' does not exist in the "
                           "structure (nodes: lox_tank_bottom, engine_mount)"));
  const std::vector<std::string> other = {"lox_pump", "engine_mount"};
  EXPECT_THAT(readError(kGood, &other),
              HasSubstr("propulsion.tank.node: node 'lox_tank_bottom' does not exist"));
}

TEST(PropulsionReader, NonPositiveAreasDensityLengthsWaveSpeeds) {
  EXPECT_THAT(readError(replace(kGood, "length: 3.0, area: 0.03", "length: 3.0, area: -0.03")),
              HasSubstr("propulsion.feedline[2].area: expected a positive number, found '-0.03'"));
  EXPECT_THAT(readError(replace(kGood, "density: 1140.0", "density: 0")),
              HasSubstr("propulsion.density: expected a positive number, found '0'"));
  EXPECT_THAT(readError(replace(kGood, "area: 9.1", "area: 0.0")),
              HasSubstr("propulsion.tank.area: expected a positive number"));
  EXPECT_THAT(readError(replace(kGood, "throat_area: 0.07", "throat_area: -1")),
              HasSubstr("propulsion.chamber.throat_area: expected a positive number"));
  EXPECT_THAT(readError(replace(kGood, "wave_speed: 1100.0", "wave_speed: 0")),
              HasSubstr("propulsion.feedline[5].wave_speed: expected a positive number"));
  EXPECT_THAT(readError(replace(kGood, "length: 12.0", "length: -12.0")),
              HasSubstr("propulsion.feedline[0].length: expected a positive number"));
  EXPECT_THAT(readError(replace(kGood, "inlet_area: 0.03", "inlet_area: 0")),
              HasSubstr("propulsion.feedline[4].inlet_area: expected a positive number"));
  EXPECT_THAT(readError(replace(kGood, "outlet_area: 0.13", "outlet_area: 10.0")),
              HasSubstr("propulsion.tank.outlet_area: expected at most the tank area"));
}

TEST(PropulsionReader, EnginesMustMatchTheJunctions) {
  const std::string e = readError(replace(kGood, "engines: 4", "engines: 3"));
  EXPECT_THAT(e, HasSubstr("propulsion.engines: 3 engine(s), but the junctions of the feedline "
                           "split the flow into 4 branch(es)"));
}

TEST(PropulsionReader, OptionalKeysAndUnknownKeys) {
  EXPECT_THAT(readError(replace(kGood, "segments: 4", "segments: 0")),
              HasSubstr("propulsion.feedline[0].segments: expected an integer in [1, 10000]"));
  EXPECT_THAT(readError(replace(kGood, "{type: junction, branches: 4}",
                                "{type: junction, branches: 4, colour: red}")),
              HasSubstr("propulsion.feedline[1].colour: unknown key 'colour'"));
  EXPECT_THAT(readError(replace(kGood, "gain: 1.1", "gain: -1.5")),
              HasSubstr("propulsion.feedline[4].gain: expected pump pressure gain m"));
  EXPECT_THAT(readError(replace(kGood, ", delay: 0.0}", ", delay: -0.1}")),
              HasSubstr("propulsion.chamber.delay: expected a non-negative number, found '-0.1'"));
  // A second pump.
  EXPECT_THAT(readError(replace(kGood, "{type: junction, branches: 4}",
                                "{type: pump, node: lox_pump, inlet_area: 0.03, "
                                "cavitation_compliance: 0, gain: 1, steady_flow: 0.1}")),
              HasSubstr("a second pump"));
}

class MeasuredTable : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::makeTempDir("propulsion-measured"); }
  std::string model(const std::string& csv_name) {
    const std::string text = replace(
        kGood, "    - {type: line, length: 2.0, area: 0.02, wave_speed: 1100.0, resistance: 1.2e7}",
        "    - {type: measured, file: " + csv_name + "}");
    return testing::writeTextFile(dir_ / "model.yaml", text).string();
  }
  std::string error(const std::string& csv_name) {
    try {
      const std::unique_ptr<io::Document> doc = model::openVehicleFile(model(csv_name));
      const std::optional<FeedSystem> feed =
          readPropulsion(doc->root().child("propulsion"), nullptr);
      doc->throwIfProblems();
      return "";
    } catch (const InputError& e) {
      return e.what();
    }
  }
  std::filesystem::path dir_;
};

const char* const kHeader =
    "frequency_hz,re_T11,im_T11,re_T12,im_T12,re_T21,im_T21,re_T22,im_T22\n";

TEST_F(MeasuredTable, TooFewPoints) {
  testing::writeTextFile(dir_ / "pump.csv", std::string(kHeader) +
                                                "1,1,0,0,0,0,0,1,0\n"
                                                "2,1,0,0,0,0,0,1,0\n"
                                                "3,1,0,0,0,0,0,1,0\n");
  const std::string e = error("pump.csv");
  EXPECT_THAT(e, HasSubstr("propulsion.feedline[5].file:"));
  EXPECT_THAT(e, HasSubstr("needs at least 4 frequencies to be interpolated, found 3"));
}

TEST_F(MeasuredTable, MissingFileAndBadColumns) {
  EXPECT_THAT(error("nope.csv"), HasSubstr("propulsion.feedline[5].file: file"));
  testing::writeTextFile(dir_ / "bad.csv", "frequency_hz,T11\n1,2\n2,3\n3,4\n4,5\n");
  EXPECT_THAT(error("bad.csv"), HasSubstr("re_T11"));
  testing::writeTextFile(dir_ / "order.csv", std::string(kHeader) +
                                                 "1,1,0,0,0,0,0,1,0\n"
                                                 "3,1,0,0,0,0,0,1,0\n"
                                                 "2,1,0,0,0,0,0,1,0\n"
                                                 "4,1,0,0,0,0,0,1,0\n");
  EXPECT_THAT(error("order.csv"), HasSubstr("strictly increasing"));
}

TEST_F(MeasuredTable, InterpolatesOnTheAxisAndRefusesOffAxis) {
  // A measured table that samples a known element (a compliance C): T21 = -j omega C.
  const double c = 3e-9;
  std::string csv = kHeader;
  for (int k = 0; k <= 200; ++k) {
    const double f = 1.0 * k;
    csv += fmt::format("{},1,0,0,0,0,{:.17g},1,0\n", f, -kTwoPi * f * c);
  }
  testing::writeTextFile(dir_ / "pump.csv", csv);
  const std::unique_ptr<io::Document> doc = model::openVehicleFile(model("pump.csv"));
  const std::optional<FeedSystem> feed = readPropulsion(doc->root().child("propulsion"), nullptr);
  doc->throwIfProblems();
  ASSERT_TRUE(feed.has_value());
  EXPECT_TRUE(feed->hasMeasuredElements());
  // Linear in omega: interpolation is exact between the points, on both half-axes.
  for (const double f : {12.3, -47.9}) {
    const Complex s(0.0, kTwoPi * f);
    const Matrix2cd t = feed->elementTransferMatrix(5, s);
    EXPECT_NEAR(std::abs(t(1, 0) - (-s * c)), 0.0, 1e-12 * std::abs(s * c));
    // R with the table equals R with the compliance it samples (a second path through the
    // general transfer-matrix updates of the sweeps).
    FeedSystemDescription d = feed->description();
    d.feedline[5] = ComplianceElement{c};
    const FeedSystem reference(d);
    EXPECT_TRUE(testing::matricesNear(Eigen::MatrixXcd(feed->velocityImpedance(s)),
                                      Eigen::MatrixXcd(reference.velocityImpedance(s)), 1e-12,
                                      testing::Tolerance::kRelative));
  }
  try {
    (void)feed->velocityImpedance(Complex(-1.0, 50.0));
    FAIL() << "off-axis evaluation accepted";
  } catch (const MeasuredElementError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("known only on the imaginary axis"));
  }
  EXPECT_THROW((void)feed->velocityImpedance(Complex(0.0, kTwoPi * 250.0)), MeasuredElementError);
  EXPECT_THROW((void)feed->asymptoticAddedMass(), MeasuredElementError);
}

}  // namespace
}  // namespace lvstab::propulsion
