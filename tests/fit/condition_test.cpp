#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "fit/condition_internal.h"

namespace lvstab::fit::detail {
namespace {

/// A random orthogonal n x n matrix (Q of the QR of a Gaussian matrix, fixed seed).
MatrixXd randomOrthogonal(Eigen::Index n, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  MatrixXd a(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) a(i, j) = normal(rng);
  const Eigen::HouseholderQR<MatrixXd> qr(a);
  return qr.householderQ();
}

/// U diag(sigma) V^T with singular values from 1 down to 1 / condition, geometrically spaced:
/// its condition number is `condition` by construction.
MatrixXd withCondition(Eigen::Index n, double condition, std::mt19937& rng) {
  VectorXd sigma(n);
  for (Eigen::Index i = 0; i < n; ++i)
    sigma(i) = n == 1 ? 1.0 : std::pow(condition, -static_cast<double>(i) / (n - 1));
  return randomOrthogonal(n, rng) * sigma.asDiagonal() * randomOrthogonal(n, rng).transpose();
}

TEST(SingularValueCondition, IsTheConstructedConditionNumberOfDenseAndTriangularMatrices) {
  // Up to 1e12 the constructed value within rounding of the construction (cond * eps
  // relative on sigma_min); and JacobiSVD, a second algorithm, on the R factor of the same
  // matrix (what the fit passes: triangular).
  std::mt19937 rng(20261217);
  constexpr double kRelativeTolerance = 1e-9;
  for (const Eigen::Index n : {1, 2, 3, 7, 23, 41}) {
    for (const double condition : {1.0, 1e3, 1e6, 1e9, 1e12}) {
      const MatrixXd m = withCondition(n, condition, rng);
      const double expected = n == 1 ? 1.0 : condition;
      const double tolerance =
          kRelativeTolerance + 100.0 * condition * std::numeric_limits<double>::epsilon();
      EXPECT_NEAR(singularValueCondition(m) / expected, 1.0, tolerance)
          << "n = " << n << ", condition " << condition;
      const Eigen::HouseholderQR<MatrixXd> qr(m);
      const MatrixXd r = qr.matrixQR().triangularView<Eigen::Upper>();
      const Eigen::JacobiSVD<MatrixXd> svd(r);
      const double jacobi = svd.singularValues()(0) / svd.singularValues()(n - 1);
      EXPECT_NEAR(singularValueCondition(r) / jacobi, 1.0, tolerance)
          << "n = " << n << ", condition " << condition;
    }
  }
}

TEST(SingularValueCondition, DiagonalAndSingularMatrices) {
  // A diagonal matrix: max |d| / min |d| (closed form); a zero column: infinite; empty: 1.
  VectorXd d(5);
  d << 3.0, -0.5, 2e-7, 40.0, 1.0;
  const MatrixXd diagonal = d.asDiagonal();
  EXPECT_NEAR(singularValueCondition(diagonal) / (40.0 / 2e-7), 1.0, 1e-12);
  MatrixXd singular = MatrixXd::Identity(4, 4);
  singular.col(2).setZero();
  EXPECT_TRUE(std::isinf(singularValueCondition(singular)));
  EXPECT_TRUE(std::isinf(singularValueCondition(MatrixXd::Zero(3, 3))));
  EXPECT_EQ(singularValueCondition(MatrixXd(0, 0)), 1.0);
}

}  // namespace
}  // namespace lvstab::fit::detail
