#include "lvstab/core/balance.h"

#include <cmath>

namespace lvstab {

Eigen::VectorXd balanceInPlace(Eigen::MatrixXd& a) {
  constexpr double kRadix = 2.0;
  constexpr double kImprovement = 0.95;  // accept a scaling that cuts c + r by >= 5 %
  constexpr int kMaxSweeps = 100;
  constexpr int kMaxScalingSteps = 2100;  // more than the binary exponent range of a double
  const Eigen::Index n = a.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  bool converged = false;
  for (int sweep = 0; sweep < kMaxSweeps && !converged; ++sweep) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double c = a.col(i).lpNorm<1>() - std::abs(a(i, i));
      const double r = a.row(i).lpNorm<1>() - std::abs(a(i, i));
      // Nothing to balance, or nothing finite to balance with (an overflowed entry would make
      // the scaling loops below run for ever).
      if (c == 0.0 || r == 0.0 || !std::isfinite(c) || !std::isfinite(r)) continue;
      double f = 1.0;
      double cc = c;
      double rr = r;
      const double s = c + r;
      int steps = 0;
      while (cc < rr / kRadix && ++steps < kMaxScalingSteps) {
        cc *= kRadix;
        rr /= kRadix;
        f *= kRadix;
      }
      while (cc >= rr * kRadix && ++steps < kMaxScalingSteps) {
        cc /= kRadix;
        rr *= kRadix;
        f /= kRadix;
      }
      if (cc + rr < kImprovement * s) {
        converged = false;
        d(i) *= f;
        a.col(i) *= f;
        a.row(i) /= f;
      }
    }
  }
  return d;
}

}  // namespace lvstab
