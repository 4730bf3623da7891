#include <gtest/gtest.h>

#include <algorithm>

#include "lvstab/core/error.h"
#include "lvstab/uncertainty/parameters.h"
#include "test_support.h"

namespace lvstab::uncertainty {
namespace {

const char* const kSmall = R"(name: t
structure:
  nodes:
    - {id: a, mass: 10.0}
    - {id: b, mass: 2.5}
  springs:
    - {between: [a, b], stiffness: 1.0e6}
  damping: {modal: 0.02}
dispersions:
  - path: structure.nodes[1].mass
    distribution: normal
    parameters: {mean: 2.5, std: 0.1}
)";

TEST(ModelDocument, ListsEveryNumericScalarByFieldPath) {
  const ModelDocument doc = ModelDocument::fromText(kSmall, "t.yaml");
  const std::vector<Parameter> ps = doc.parameters();
  std::vector<std::string> paths;
  for (const Parameter& p : ps) paths.push_back(p.path);
  const std::vector<std::string> expected = {"structure.nodes[0].mass", "structure.nodes[1].mass",
                                             "structure.springs[0].stiffness",
                                             "structure.damping.modal"};
  EXPECT_EQ(paths, expected);  // ids, names and the dispersions section are not parameters
  EXPECT_DOUBLE_EQ(ps[2].value, 1.0e6);
}

TEST(ModelDocument, ReplacesValuesAndReloadsTheVehicle) {
  const ModelDocument doc = ModelDocument::fromText(kSmall, "t.yaml");
  const model::Vehicle v = doc.vehicleWith({{"structure.nodes[1].mass", 3.25}});
  ASSERT_TRUE(v.structure);
  EXPECT_DOUBLE_EQ(v.structure->M().coeff(1, 1), 3.25);
  // A value survives the text round trip bit for bit.
  const double odd = 0.1 + 0.2;
  const ModelDocument again =
      ModelDocument::fromText(doc.textWith({{"structure.damping.modal", odd}}), "again");
  EXPECT_EQ(again.value("structure.damping.modal"), odd);
  EXPECT_TRUE(again.dispersionsText().empty());
  EXPECT_FALSE(doc.dispersionsText().empty());
}

TEST(ModelDocument, UnknownPathIsAnInputErrorNamingIt) {
  const ModelDocument doc = ModelDocument::fromText(kSmall, "t.yaml");
  for (const char* bad : {"structure.nodes[7].mass", "structure.nodes[0].weight",
                          "structure.nodes[0].id", "propulsion.tank.area", "structure..x"}) {
    try {
      (void)doc.vehicleWith({{bad, 1.0}});
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("t.yaml"), std::string::npos) << e.what();
    }
  }
}

TEST(ModelDocument, ExamplesRoundTrip) {
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const model::Vehicle original =
      model::loadVehicle(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const model::Vehicle rebuilt = doc.vehicleWith({});
  EXPECT_EQ(MatrixXd(rebuilt.structure->M()), MatrixXd(original.structure->M()));
  EXPECT_EQ(MatrixXd(rebuilt.structure->K()), MatrixXd(original.structure->K()));
  EXPECT_GT(doc.parameters().size(), 30U);
}

}  // namespace
}  // namespace lvstab::uncertainty
