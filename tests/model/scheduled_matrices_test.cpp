// A structure given per time as Matrix Market files: matrices interpolated linearly in time.
#include <cmath>
#include <string>

#include <fmt/format.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "lvstab/core/error.h"
#include "lvstab/io/diagnostics.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/structure/modal_analysis.h"
#include "test_support.h"

namespace lvstab::model {
namespace {

using ::testing::HasSubstr;

/// Interpolated matrices against the hand values: rounding only.
constexpr double kHandTolerance = 1e-13;

std::string diagonalMass(double m1, double m2) {
  return fmt::format("%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 {}\n2 2 {}\n", m1,
                     m2);
}

std::string spring(double k) {
  return fmt::format(
      "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 {}\n2 1 {}\n2 2 {}\n", k, -k, k);
}

/// Two masses and a spring at 0 and 100 s: the first mass drains from 2000 to 1000 kg, the
/// spring stiffens from 2e6 to 4e6 N/m.
std::filesystem::path writeModel(const std::string& matrices_yaml) {
  const std::filesystem::path dir = testing::makeTempDir("scheduled_matrices");
  testing::writeTextFile(dir / "M0.mtx", diagonalMass(2000.0, 1000.0));
  testing::writeTextFile(dir / "M1.mtx", diagonalMass(1000.0, 1000.0));
  testing::writeTextFile(dir / "K0.mtx", spring(2.0e6));
  testing::writeTextFile(dir / "K1.mtx", spring(4.0e6));
  return testing::writeTextFile(
      dir / "v.yaml", "structure:\n  matrices: " + matrices_yaml + "\n  damping: {modal: 0.02}\n");
}

const std::string kPerTime =
    "{time: [0, 100], mass: [M0.mtx, M1.mtx], stiffness: [K0.mtx, K1.mtx], dofs: [a, b]}";

TEST(ScheduledMatrices, InterpolatedLinearlyBetweenTheTimes) {
  const ScheduledVehicle sv = ScheduledVehicle::load(writeModel(kPerTime));
  ASSERT_TRUE(sv.isScheduled());
  EXPECT_EQ(sv.scheduledFields(), std::vector<std::string>{"structure.matrices"});
  EXPECT_EQ(sv.knotTimes(), (std::vector<double>{0.0, 100.0}));
  const Vehicle v = sv.at(25.0);
  // 0.75 M0 + 0.25 M1 = diag(1750, 1000); 0.75 x 2e6 + 0.25 x 4e6 = 2.5e6 N/m.
  Eigen::MatrixXd M_hand(2, 2);
  M_hand << 1750.0, 0.0, 0.0, 1000.0;
  Eigen::MatrixXd K_hand(2, 2);
  K_hand << 2.5e6, -2.5e6, -2.5e6, 2.5e6;
  EXPECT_TRUE(testing::matricesNear(Eigen::MatrixXd(v.structure->M()), M_hand, kHandTolerance,
                                    testing::Tolerance::kRelative));
  EXPECT_TRUE(testing::matricesNear(Eigen::MatrixXd(v.structure->K()), K_hand, kHandTolerance,
                                    testing::Tolerance::kRelative));
  // Two masses on a spring: omega^2 = k (m1 + m2) / (m1 m2).
  const structure::ModalResult modes = structure::computeModes(*v.structure);
  const double omega = std::sqrt(2.5e6 * (1750.0 + 1000.0) / (1750.0 * 1000.0));
  EXPECT_NEAR(modes.frequency_hz(modes.frequency_hz.size() - 1), omega / (2.0 * M_PI),
              kHandTolerance * omega);
}

TEST(ScheduledMatrices, OneFileServesEveryTime) {
  const ScheduledVehicle sv = ScheduledVehicle::load(
      writeModel("{time: [0, 100], mass: [M0.mtx, M1.mtx], stiffness: K0.mtx, dofs: [a, b]}"));
  EXPECT_DOUBLE_EQ(Eigen::MatrixXd(sv.at(50.0).structure->K())(0, 0), 2.0e6);
  EXPECT_DOUBLE_EQ(Eigen::MatrixXd(sv.at(50.0).structure->M())(0, 0), 1500.0);
}

std::string loadError(const std::string& matrices_yaml) {
  try {
    (void)ScheduledVehicle::load(writeModel(matrices_yaml));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ScheduledMatrices, ErrorsNameTheFieldAndWhatWasFound) {
  EXPECT_THAT(loadError("{time: [0, 100], mass: [M0.mtx], stiffness: K0.mtx, dofs: [a, b]}"),
              HasSubstr("structure.matrices.mass: expected 2 files (one per time), found 1"));
  EXPECT_THAT(
      loadError("{time: [100, 0], mass: [M0.mtx, M1.mtx], stiffness: K0.mtx, dofs: [a, b]}"),
      HasSubstr("strictly increasing"));
  EXPECT_THAT(
      loadError("{time: [0, 100], mass: [M0.mtx, M9.mtx], stiffness: K0.mtx, dofs: [a, b]}"),
      HasSubstr("structure.matrices.mass[1]"));
  EXPECT_THAT(
      loadError("{time: [0, 100], mass: [M0.mtx, K1.mtx], stiffness: K0.mtx, dofs: [a, b]}"),
      HasSubstr("mass"));  // a singular "mass" matrix at the second time
}

TEST(ScheduledMatrices, OutsideTheTimesIsAnError) {
  const ScheduledVehicle sv = ScheduledVehicle::load(writeModel(kPerTime));
  EXPECT_THROW((void)sv.at(101.0), InputError);
}

TEST(ScheduledMatrices, LoadVehicleAsksForATime) {
  try {
    (void)loadVehicle(writeModel(kPerTime));
    ADD_FAILURE() << "no error";
  } catch (const io::ModelFileError& e) {
    EXPECT_THAT(e.what(), HasSubstr("structure.matrices"));
    EXPECT_THAT(e.what(), HasSubstr("--time T"));
  }
}

}  // namespace
}  // namespace lvstab::model
