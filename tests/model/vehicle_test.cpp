#include "lvstab/model/vehicle.h"

#include <string>

#include <gtest/gtest.h>

#include "test_support.h"
#include "two_node_vehicle.h"

namespace lvstab::model {
namespace {

const std::string kVehicle = std::string("\nname: two-node test vehicle") + kTwoNodeVehicle;

std::string errorOf(const std::string& text) {
  try {
    (void)loadVehicleText(text, "v.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Vehicle, ReadsAndCrossChecksSections) {
  const Vehicle vehicle = loadVehicleText(kVehicle, "v.yaml");
  ASSERT_TRUE(vehicle.structure.has_value());
  ASSERT_TRUE(vehicle.propulsion.has_value());
  ASSERT_TRUE(vehicle.coupling_dofs.has_value());
  EXPECT_EQ(vehicle.coupling_dofs->velocityDofs(),
            (std::vector<Eigen::Index>{0, 1}));         // tank, pump
  EXPECT_EQ(vehicle.coupling_dofs->forceDofs()[3], 1);  // chamber
  EXPECT_TRUE(vehicle.effective_mass.has_value());
  const std::string summary = summarize(vehicle);
  EXPECT_NE(summary.find("structure: 2 DOFs, total mass 23000.0 kg"), std::string::npos) << summary;
}

TEST(Vehicle, PropulsionNodeMustExistInTheStructure) {
  std::string text = kVehicle;
  text.replace(text.find("node: engine, inlet"), 12, "node: engien");
  const std::string message = errorOf(text);
  EXPECT_NE(message.find("propulsion.feedline[1].node"), std::string::npos) << message;
  EXPECT_NE(message.find("engien"), std::string::npos) << message;
}

TEST(Vehicle, EveryProblemOfEverySectionIsReported) {
  std::string text = kVehicle;
  text.replace(text.find("mass: 3000.0"), 12, "mass: -3.0");
  text.replace(text.find("density: 1000.0"), 15, "density: 0.0");
  const std::string message = errorOf(text);
  EXPECT_NE(message.find("structure.nodes[1].mass"), std::string::npos) << message;
  EXPECT_NE(message.find("propulsion.density"), std::string::npos) << message;
}

TEST(Vehicle, LightTankNodeIsPhysicallyInconsistent) {
  // A tank-bottom node far lighter than the liquid column above it: the effective mass
  // M_s - L_sp M_pq L_qs is not positive definite (seed eq. 25).
  std::string text = kVehicle;
  text.replace(text.find("mass: 20000.0"), 13, "mass: 1.0");
  text.replace(text.find("liquid_height: 2.0"), 18, "liquid_height: 30.0");
  try {
    (void)loadVehicleText(text, "v.yaml");
    FAIL() << "expected ModelInconsistencyError";
  } catch (const ModelInconsistencyError& e) {
    EXPECT_NE(std::string(e.what()).find("tank_bottom"), std::string::npos) << e.what();
  }
}

TEST(Vehicle, JsonFileWithTabsReadsLikeYaml) {
  // The same two-node structure in JSON (tab-indented, as JSON writers often emit) and YAML.
  const auto dir = testing::makeTempDir("json");
  const auto json = testing::writeTextFile(
      dir / "v.json",
      "{\n\t\"structure\": {\n\t\t\"nodes\": [{\"id\": \"a\", \"mass\": 10.0}, "
      "{\"id\": \"b\", \"mass\": 5.0}],\n\t\t\"springs\": [{\"between\": [\"a\", "
      "\"b\"], \"stiffness\": 1e6}]\n\t}\n}\n");
  const auto yaml = testing::writeTextFile(dir / "v.yaml", R"(structure:
  nodes: [{id: a, mass: 10.0}, {id: b, mass: 5.0}]
  springs: [{between: [a, b], stiffness: 1.0e6}]
)");
  const Vehicle from_json = loadVehicle(json);
  const Vehicle from_yaml = loadVehicle(yaml);
  ASSERT_TRUE(from_json.structure && from_yaml.structure);
  EXPECT_EQ(from_json.structure->dofLabels(), from_yaml.structure->dofLabels());
  EXPECT_TRUE(testing::matricesNear(Eigen::MatrixXd(from_json.structure->K()),
                                    Eigen::MatrixXd(from_yaml.structure->K()), 0.0,
                                    testing::Tolerance::kAbsolute));
  // A JSON error is located by line too.
  const auto bad =
      testing::writeTextFile(dir / "bad.json", "{\n\t\"structure\": {\n\t\t\"nodes\": 3\n\t}\n}\n");
  try {
    (void)loadVehicle(bad);
    FAIL() << "expected ModelFileError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json:3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("structure.nodes"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lvstab::model
