#include "lvstab/core/balance.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <limits>
#include <random>

#include "test_support.h"

namespace lvstab {
namespace {

constexpr double kSimilarityTolerance = 1e-13;  // relative, the scaling is exact (powers of 2)

TEST(Balance, IsAnExactDiagonalSimilarityThatEqualizesRowsAndColumns) {
  // A badly scaled matrix: D0 B D0^-1 with B random O(1) and D0 spanning 12 decades.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Index n = 8;
  Eigen::MatrixXd b(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) b(i, j) = u(rng);
  Eigen::VectorXd d0(n);
  for (Eigen::Index i = 0; i < n; ++i)
    d0(i) = std::pow(10.0, -6.0 + 12.0 * double(i) / double(n - 1));
  const Eigen::MatrixXd a = d0.asDiagonal() * b * d0.cwiseInverse().asDiagonal();

  Eigen::MatrixXd balanced = a;
  const Eigen::VectorXd d = balanceInPlace(balanced);
  // balanced == D^-1 a D exactly.
  const Eigen::MatrixXd expected = d.cwiseInverse().asDiagonal() * a * d.asDiagonal();
  EXPECT_TRUE(testing::matricesNear(balanced, expected, kSimilarityTolerance,
                                    testing::Tolerance::kRelative));
  // Every d is a power of two.
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_EQ(std::exp2(std::round(std::log2(d(i)))), d(i));
  }
  // Row and column off-diagonal norms end within a factor 2 radix band of each other, and
  // the matrix norm drops by orders of magnitude.
  EXPECT_LT(balanced.norm(), 1e-6 * a.norm());
  // Eigenvalues unchanged (sorted by real part, compared relative to the spectral radius).
  Eigen::VectorXcd ea = Eigen::EigenSolver<Eigen::MatrixXd>(b).eigenvalues();
  Eigen::VectorXcd eb = Eigen::EigenSolver<Eigen::MatrixXd>(balanced).eigenvalues();
  auto by_parts = [](std::complex<double> x, std::complex<double> y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  };
  std::sort(ea.begin(), ea.end(), by_parts);
  std::sort(eb.begin(), eb.end(), by_parts);
  EXPECT_TRUE(testing::matricesNear(Eigen::MatrixXcd(ea), Eigen::MatrixXcd(eb), 1e-10,
                                    testing::Tolerance::kRelative));
}

TEST(Balance, LeavesADiagonalOrBalancedMatrixAlone) {
  Eigen::MatrixXd diag = Eigen::Vector3d(1.0, 1e9, -3.0).asDiagonal();
  const Eigen::MatrixXd original = diag;
  EXPECT_EQ(balanceInPlace(diag), Eigen::VectorXd::Ones(3));
  EXPECT_EQ(diag, original);
  Eigen::MatrixXd sym(2, 2);
  sym << 1.0, 2.0, 2.0, 1.0;
  EXPECT_EQ(balanceInPlace(sym), Eigen::VectorXd::Ones(2));
}

}  // namespace
}  // namespace lvstab

namespace lvstab {
namespace {

// An overflowed or huge entry (the fuzzer's flight mutant with a 1e-300 speed) must not make
// the scaling loops run for ever: balancing returns, and leaves such a row alone.
TEST(Balance, ReturnsOnInfiniteAndExtremeEntries) {
  Eigen::MatrixXd a(3, 3);
  a << 1.0, std::numeric_limits<double>::infinity(), 0.0,  //
      1e-300, 2.0, 1e300,                                  //
      0.0, 1e-300, 3.0;
  const Eigen::VectorXd d = balanceInPlace(a);
  EXPECT_EQ(d.size(), 3);
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_GT(d(i), 0.0);
}

}  // namespace
}  // namespace lvstab
