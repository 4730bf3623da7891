#include "condition_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Householder>

namespace lvstab::fit::detail {

namespace {

/// The diagonal d and superdiagonal e of the upper bidiagonal B = U^T m V (Householder
/// reflections from the left on the columns, from the right on the rows).
void bidiagonalize(MatrixXd a, VectorXd& d, VectorXd& e) {
  const Eigen::Index n = a.rows();
  d.resize(n);
  e.resize(std::max<Eigen::Index>(n - 1, 0));
  VectorXd workspace(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    double tau = 0.0;
    double beta = 0.0;
    VectorXd essential(n - k - 1);
    a.col(k).tail(n - k).makeHouseholder(essential, tau, beta);
    d(k) = beta;
    a.bottomRightCorner(n - k, n - k - 1)
        .applyHouseholderOnTheLeft(essential, tau, workspace.data());
    if (k + 1 >= n) break;
    VectorXd row_essential(n - k - 2);
    a.row(k).tail(n - k - 1).makeHouseholder(row_essential, tau, beta);
    e(k) = beta;
    a.bottomRightCorner(n - k - 1, n - k - 1)
        .applyHouseholderOnTheRight(row_essential, tau, workspace.data());
  }
}

/// Relative accuracy of the bisection for the extreme singular values: a condition number
/// is reported to a few digits; 1e-12 is far below what the bidiagonal's own rounding allows
/// for sigma_min (eps sigma_max absolute).
constexpr double kBisectionRelativeWidth = 1e-12;
/// sigma_min below this fraction of the Gershgorin bound counts as 0 (condition number +inf);
/// above, it is found (to rounding noise, as an SVD's, when the matrix is singular to working
/// precision).
constexpr double kSmallestResolved = 1e-300;
constexpr int kMaxBisections = 200;

/// Number of eigenvalues below x of the symmetric tridiagonal with zero diagonal and
/// off-diagonal `off` (Sturm count by the LDL^T pivots of T - x I).
Eigen::Index countBelow(const VectorXd& off, double x) {
  const double tiny = std::numeric_limits<double>::min();
  double q = -x;
  Eigen::Index count = q < 0.0 ? 1 : 0;
  for (Eigen::Index i = 0; i < off.size(); ++i) {
    if (q == 0.0) q = -tiny;  // a zero pivot: perturbed, as in LAPACK's dstebz
    q = -x - off(i) * off(i) / q;
    if (q < 0.0) ++count;
  }
  return count;
}

/// The k-th smallest eigenvalue (1-based) in (lo, hi], count(lo) < k <= count(hi), by
/// bisection, geometric when both ends are positive (relative accuracy for small values).
double bisect(const VectorXd& off, Eigen::Index k, double lo, double hi) {
  for (int it = 0; it < kMaxBisections && hi - lo > kBisectionRelativeWidth * hi; ++it) {
    const double mid = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    (countBelow(off, mid) < k ? lo : hi) = mid;
  }
  return hi;
}

}  // namespace

double singularValueCondition(const MatrixXd& m) {
  if (m.size() == 0) return 1.0;
  VectorXd d;
  VectorXd e;
  bidiagonalize(m, d, e);
  // Golub-Kahan: the 2n x 2n symmetric tridiagonal with zero diagonal and off-diagonal
  // d1, e1, d2, e2, ..., dn has the eigenvalues +/- sigma_i of B (and of m): sigma_min is its
  // (n+1)-th smallest eigenvalue, sigma_max its largest.
  const Eigen::Index n = d.size();
  VectorXd off(2 * n - 1);
  for (Eigen::Index k = 0; k < n; ++k) {
    off(2 * k) = d(k);
    if (k + 1 < n) off(2 * k + 1) = e(k);
  }
  const VectorXd a = off.cwiseAbs();
  double gershgorin = 0.0;  // >= sigma_max
  for (Eigen::Index i = 0; i <= a.size(); ++i) {
    const double left = i > 0 ? a(i - 1) : 0.0;
    const double right = i < a.size() ? a(i) : 0.0;
    gershgorin = std::max(gershgorin, left + right);
  }
  if (!(gershgorin > 0.0)) return std::numeric_limits<double>::infinity();  // m = 0
  if (!std::isfinite(gershgorin)) return std::numeric_limits<double>::quiet_NaN();
  const double upper = gershgorin * (1.0 + 4.0 * std::numeric_limits<double>::epsilon());
  // sigma_max >= the largest |entry| of B: the bracket [max |off|, Gershgorin].
  const double largest = bisect(off, 2 * n, 0.5 * a.maxCoeff(), upper);
  const double floor = kSmallestResolved * gershgorin;
  if (countBelow(off, floor) >= n + 1) return std::numeric_limits<double>::infinity();
  const double smallest = bisect(off, n + 1, floor, upper);
  return largest / smallest;
}

}  // namespace lvstab::fit::detail
