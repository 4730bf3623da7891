// Reading the `structure` section: the forms agree, and bad input gives the exact field path.
#include "lvstab/structure/structure_reader.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lvstab/io/diagnostics.h"
#include "lvstab/model/vehicle_file.h"
#include "lvstab/structure/matrix_market.h"
#include "lvstab/structure/modal_analysis.h"
#include "structure_test_util.h"
#include "test_support.h"

namespace lvstab::structure {
namespace {

using ::testing::HasSubstr;
using testutil::modelFromYaml;
using testutil::readError;

constexpr double kTightRelative = 1e-11;

StructuralModel modelFromFile(const std::filesystem::path& path) {
  const std::unique_ptr<io::Document> doc = model::openVehicleFile(path);
  std::optional<StructuralModel> s = readStructure(doc->root().child("structure"));
  doc->throwIfProblems();
  return std::move(*s);
}

std::string fileError(const std::filesystem::path& path) {
  try {
    (void)modelFromFile(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return {};
}

/// lambda_j = 4 k/m sin^2(j pi / 2n) for the 4-mass chain of tests/data/structure/chain4.
void expectChain4Modes(const StructuralModel& model) {
  const double m = 2000.0;
  const double k = 3.0e7;
  const ModalResult modes = computeModes(model);
  ASSERT_TRUE(modes.ok());
  ASSERT_EQ(modes.size(), 4);
  EXPECT_TRUE(modes.rigid[0]);
  for (int j = 1; j < 4; ++j) {
    const double s = std::sin(j * std::numbers::pi / 8.0);
    EXPECT_TRUE(
        testing::relativelyNear(modes.omega_squared(j), 4.0 * k / m * s * s, kTightRelative))
        << "mode " << j;
  }
}

TEST(StructureReader, NodesAndSpringsGiveLabelsAndMatrices) {
  const StructuralModel model =
      modelFromFile(testing::testDataPath("structure/chain4/chain4_nodes.yaml"));
  EXPECT_EQ(model.size(), 4);
  EXPECT_THAT(model.dofLabels(), ::testing::ElementsAre("nose", "upper", "lower", "tail"));
  EXPECT_EQ(model.dofIndex("lower"), 2);
  EXPECT_EQ(model.findDof("pmup"), std::nullopt);
  EXPECT_THROW((void)model.dofIndex("pmup"), InputError);
  EXPECT_DOUBLE_EQ(model.rigidBodyMass(), 8000.0);
  EXPECT_DOUBLE_EQ(model.K().coeff(1, 1), 6.0e7);
  EXPECT_DOUBLE_EQ(model.K().coeff(1, 2), -3.0e7);
  EXPECT_EQ(model.damping().kind, DampingKind::kNone);
  EXPECT_EQ(model.C().nonZeros(), 0);
  expectChain4Modes(model);
}

TEST(StructureReader, MatrixMarketGivesTheSameModesAsNodesAndSprings) {
  const StructuralModel from_files =
      modelFromFile(testing::testDataPath("structure/chain4/chain4.yaml"));
  EXPECT_THAT(from_files.dofLabels(), ::testing::ElementsAre("nose", "upper", "lower", "tail"));
  expectChain4Modes(from_files);
  // Array format, symmetric storage, the same numbers.
  const SparseMatrixd K_array =
      readMatrixMarket(testing::testDataPath("structure/chain4/K_array.mtx"));
  EXPECT_TRUE(testing::matricesNear(MatrixXd(K_array), MatrixXd(from_files.K()), 0.0,
                                    testing::Tolerance::kAbsolute));
}

TEST(StructureReader, MatrixMarketWrittenAtTestTimeRoundTripsABarModel) {
  // A bar model exported with writeMatrixMarket and read back through `matrices` keeps its
  // modes: the closed-form discrete bar frequencies (see modal_analysis_test.cpp).
  const double length = 12.0;
  const double ea = 3.0e9;
  const double mpl = 500.0;
  const int elements = 16;
  const StructuralModel bars =
      modelFromYaml(testutil::uniformBarYaml(length, ea, mpl, elements, "consistent"));
  const std::filesystem::path dir = testing::makeTempDir("structure-mtx");
  writeMatrixMarket(dir / "M.mtx", bars.M(), true);
  writeMatrixMarket(dir / "K.mtx", bars.K(), false);
  std::string dofs;
  for (const std::string& l : bars.dofLabels()) dofs += (dofs.empty() ? "" : ", ") + l;
  testing::writeTextFile(
      dir / "bar.yaml",
      "structure:\n  matrices: {mass: M.mtx, stiffness: K.mtx, dofs: [" + dofs + "]}\n");
  const StructuralModel from_files = modelFromFile(dir / "bar.yaml");
  const ModalResult modes = computeModes(from_files);
  ASSERT_TRUE(modes.ok());
  const double a = std::sqrt(ea / mpl);
  const double h = length / elements;
  for (int j = 1; j <= elements; ++j) {
    const double c = std::cos(j * std::numbers::pi / elements);
    const double expected = 6.0 * a * a / (h * h) * (1.0 - c) / (2.0 + c);
    EXPECT_TRUE(testing::relativelyNear(modes.omega_squared(j), expected, 1e-10)) << j;
  }
}

TEST(StructureReader, BarStationsAndElements) {
  const StructuralModel model =
      modelFromFile(testing::testDataPath("structure/small_vehicle.yaml"));
  // 2 nodes + 3 stations + (4-1) + (6-1) inner nodes.
  EXPECT_EQ(model.size(), 13);
  EXPECT_EQ(model.dofLabels()[0], "payload");
  EXPECT_TRUE(model.findDof("aft_skirt+3").has_value());
  EXPECT_FALSE(model.findDof("aft_skirt+4").has_value());
  // 3000 + 1500 + 800*6 + 1500*12 + 400.
  EXPECT_DOUBLE_EQ(model.rigidBodyMass(), 27700.0);
  EXPECT_EQ(model.damping().kind, DampingKind::kModal);
  EXPECT_EQ(computeModes(model).rigidCount(), 1u);
}

TEST(StructureReader, LumpedBarMassIsDiagonal) {
  const StructuralModel model =
      modelFromYaml(testutil::uniformBarYaml(10.0, 1.0e9, 100.0, 5, "lumped"));
  const MatrixXd M = MatrixXd(model.M());
  EXPECT_TRUE(M.isDiagonal());
  EXPECT_DOUBLE_EQ(M(0, 0), 100.0);  // half of one 2 m element
  EXPECT_DOUBLE_EQ(M(2, 2), 200.0);
  EXPECT_DOUBLE_EQ(model.rigidBodyMass(), 1000.0);
}

TEST(StructureReader, RayleighDamping) {
  const StructuralModel model = modelFromYaml(
      testutil::chainYaml(3, 10.0, 1.0e4, "  damping: {rayleigh: {alpha: 0.5, beta: 0.001}}\n"));
  const MatrixXd expected = 0.5 * MatrixXd(model.M()) + 0.001 * MatrixXd(model.K());
  EXPECT_TRUE(
      testing::matricesNear(MatrixXd(model.C()), expected, 1e-15, testing::Tolerance::kRelative));
}

TEST(StructureReader, ExplicitDampingMatrix) {
  const std::filesystem::path dir = testing::makeTempDir("structure-c");
  const std::filesystem::path data = testing::testDataPath("structure/chain4");
  testing::writeTextFile(dir / "v.yaml",
                         "structure:\n  matrices: {mass: " + (data / "M.mtx").string() +
                             ", stiffness: " + (data / "K.mtx").string() +
                             ", damping: " + (data / "C.mtx").string() + ", dofs: [a, b, c, d]}\n");
  const StructuralModel model = modelFromFile(dir / "v.yaml");
  EXPECT_EQ(model.damping().kind, DampingKind::kMatrix);
  EXPECT_DOUBLE_EQ(model.C().coeff(0, 1), -1.0e4);
  EXPECT_DOUBLE_EQ(model.C().coeff(1, 0), -1.0e4);
  EXPECT_DOUBLE_EQ(model.C().coeff(2, 2), 0.0);
}

TEST(StructureReader, JsonModelFile) {
  const std::filesystem::path dir = testing::makeTempDir("structure-json");
  testing::writeTextFile(
      dir / "v.json",
      R"({"structure": {"nodes": [{"id": "a", "mass": 2.0}, {"id": "b", "mass": 2.0}],
                              "springs": [{"between": ["a", "b"], "stiffness": 8.0}]}})");
  const ModalResult modes = computeModes(modelFromFile(dir / "v.json"));
  ASSERT_EQ(modes.size(), 2);
  EXPECT_TRUE(testing::relativelyNear(modes.omega_squared(1), 8.0, kTightRelative));  // k(2/m)
}

struct BadCase {
  const char* file;
  const char* location;     // file:line:col
  const char* message;      // path: message
  const char* detail = "";  // a second part of the message (after a file name)
};

class BadStructureFile : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadStructureFile, ReportsFieldPathAndReason) {
  const BadCase& c = GetParam();
  const std::filesystem::path path = testing::testDataPath(std::string("structure/bad/") + c.file);
  const std::string error = fileError(path);
  ASSERT_FALSE(error.empty()) << c.file << " was accepted";
  EXPECT_THAT(error, HasSubstr(path.string() + ":" + c.location + ": ")) << error;
  EXPECT_THAT(error, HasSubstr(c.message)) << error;
  EXPECT_THAT(error, HasSubstr(c.detail)) << error;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadStructureFile,
    ::testing::Values(
        BadCase{"negative_mass.yaml", "4:30",
                "structure.nodes[1].mass: expected a positive number, found '-12.0'"},
        BadCase{"zero_mass.yaml", "3:27",
                "structure.nodes[0].mass: expected a positive number, found '0'"},
        BadCase{"unknown_node.yaml", "11:24",
                "structure.springs[3].between[1]: unknown node 'pmup'"},
        BadCase{"duplicate_id.yaml", "5:12",
                "structure.nodes[2].id: duplicate id 'payload' (already defined at "
                "structure.nodes[0].id)"},
        BadCase{"self_spring.yaml", "7:24",
                "structure.springs[1].between[1]: a spring between node 'tank' and itself"},
        BadCase{"zero_stiffness.yaml", "6:45",
                "structure.springs[0].stiffness: expected a positive number, found '0.0'"},
        BadCase{"mistyped_stiffness.yaml", "6:36",
                "structure.springs[0].stiffness: expected a positive number, found 'stiff'"},
        BadCase{"missing_mass.yaml", "4:7",
                "structure.nodes[1].mass: missing required field 'mass'"},
        BadCase{"unknown_key.yaml", "5:3", "structure.sprigns: unknown key 'sprigns'"},
        BadCase{"malformed.yaml", "4:7", "not well-formed YAML/JSON"},
        BadCase{"disconnected.yaml", "2:3",
                "structure: the structure is not connected: 'pump', 'engine' are not joined by "
                "springs or bars (stiffness) to 'payload'"},
        BadCase{
            "modal_list_length.yaml", "9:20",
            "structure.damping.modal: expected 2 damping ratios (one per elastic mode: 3 DOFs - "
            "1 rigid-body mode), found 3"},
        BadCase{"bar_positions.yaml", "6:30",
                "structure.bars.stations[2].position: expected a position greater than the "
                "previous station's (5 m)"},
        BadCase{"damping_two_kinds.yaml", "7:12",
                "structure.damping: expected one of 'modal', 'rayleigh', not both"},
        BadCase{"matrices_nonsymmetric.yaml", "2:48",
                "structure.matrices.stiffness: the stiffness matrix is not symmetric: entry (2, 1) "
                "is -20000000 but (1, 2) is -30000000 (DOFs 'b' and 'a')"},
        BadCase{"matrices_indefinite_stiffness.yaml", "2:48",
                "structure.matrices.stiffness: the stiffness matrix is indefinite (not positive "
                "semi-definite)"},
        BadCase{"matrices_indefinite_mass.yaml", "2:20",
                "structure.matrices.mass: the mass matrix is not positive definite (its lowest "
                "eigenvalue is -1000 kg)"},
        BadCase{"matrices_dofs_count.yaml", "2:71",
                "structure.matrices.dofs: expected 4 DOF labels (one per row of the 4 x 4 "
                "matrices), found 3"},
        BadCase{"matrices_bad_entry.yaml", "2:48", "structure.matrices.stiffness: ",
                "chain4/K_bad_entry.mtx:5: entry (5, 2) is outside the 4 x 4 matrix"},
        BadCase{"matrices_disconnected.yaml", "2:3",
                "structure: the structure is not connected: 'c', 'd' are not joined"},
        BadCase{"matrices_missing_file.yaml", "2:48", "structure.matrices.stiffness: file '",
                "chain4/nothing.mtx' does not exist"},
        BadCase{"matrices_with_nodes.yaml", "3:13",
                "structure.matrices: 'matrices' replaces 'nodes', 'springs' and 'bars'"},
        BadCase{"matrices_damping_twice.yaml", "3:12",
                "structure.damping: the damping is given twice"}));

TEST(StructureReader, IndefiniteStiffnessNamesTheLowestEigenvalue) {
  // Chain 1-2 (k), 2-3 (-k), 3-4 (k), m = 2000: lowest eigenvalue of (K, M) is -k sqrt(2) / m.
  const std::string error =
      fileError(testing::testDataPath("structure/bad/matrices_indefinite_stiffness.yaml"));
  EXPECT_THAT(error, HasSubstr(fmt::format("{:.6g} rad^2/s^2", -3.0e7 * std::sqrt(2.0) / 2000.0)));
}

TEST(StructureReader, EveryProblemIsReported) {
  const std::string error = readError(
      "structure:\n"
      "  nodes: [{id: a, mass: -1}, {id: b, mass: 0}]\n"
      "  springs: [{between: [a, c], stiffness: -5}]\n");
  EXPECT_THAT(error, HasSubstr("structure.nodes[0].mass"));
  EXPECT_THAT(error, HasSubstr("structure.nodes[1].mass"));
  EXPECT_THAT(error, HasSubstr("structure.springs[0].between[1]: unknown node 'c'"));
  EXPECT_THAT(error, HasSubstr("structure.springs[0].stiffness"));
}

TEST(StructureReader, MoreBadInput) {
  EXPECT_THAT(readError("structure:\n  damping: {modal: 0.02}\n"),
              HasSubstr("structure: expected 'nodes' and 'springs', 'bars', or 'matrices'"));
  EXPECT_THAT(readError(testutil::chainYaml(2, 1.0, 1.0, "  damping: {modal: 1.5}\n")),
              HasSubstr("structure.damping.modal: expected a number in [0, 1), found '1.5'"));
  EXPECT_THAT(readError(testutil::chainYaml(2, 1.0, 1.0, "  damping: {viscous: 1.5}\n")),
              HasSubstr("structure.damping.viscous: unknown key 'viscous'"));
  EXPECT_THAT(readError(testutil::chainYaml(2, 1.0, 1.0, "  damping: {rayleigh: {alpha: -1}}\n")),
              HasSubstr("structure.damping.rayleigh.alpha: expected a non-negative number"));
  EXPECT_THAT(
      readError("structure:\n  nodes: [{id: a, mass: 1}, {id: b, mass: 1}]\n"
                "  springs: [{between: [a], stiffness: 1}]\n"),
      HasSubstr("structure.springs[0].between: expected a list of 2 node ids, found 1 item(s)"));
  EXPECT_THAT(readError("structure:\n  bars:\n    stations: [{id: a, position: 0, "
                        "mass_per_length: 1, EA: 1}]\n"),
              HasSubstr("structure.bars.stations: expected at least 2 stations"));
  EXPECT_THAT(
      readError("structure:\n  bars:\n    stations:\n"
                "      - {id: a, position: 0, mass_per_length: 1, EA: 0}\n"
                "      - {id: b, position: 1, EA: 5}\n"),
      ::testing::AllOf(HasSubstr("structure.bars.stations[0].EA: expected a positive number"),
                       HasSubstr("structure.bars.stations[1].EA: the last station ends the "
                                 "chain")));
  EXPECT_THAT(readError("structure:\n  bars:\n    mass: heavy\n    stations:\n"
                        "      - {id: a, position: 0, mass_per_length: 1, EA: 1}\n"
                        "      - {id: b, position: 1}\n"),
              HasSubstr("structure.bars.mass: expected one of 'consistent', 'lumped'"));
  EXPECT_THAT(readError("structure:\n  nodes: [{id: a, mass: 1}]\n  bars:\n    stations:\n"
                        "      - {id: a, position: 0, mass_per_length: 1, EA: 1}\n"
                        "      - {id: b, position: 1}\n"),
              HasSubstr("structure.bars.stations[0].id: duplicate id 'a'"));
}

}  // namespace
}  // namespace lvstab::structure
