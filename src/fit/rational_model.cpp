#include "lvstab/fit/rational_model.h"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "src_fit_detail.h"

namespace lvstab::fit {

MatrixXcd RationalModel::evaluate(Complex s) const {
  // H(s) = sum_n C_n / (s - a_n) + D + s E (seed 000, eq. 13). A pair is summed as
  // C u + conj(C) v with u = 1/(s - a), v = 1/(s - conj a), so that evaluating at conj(s)
  // swaps u and v for their exact conjugates (detail::reciprocal is conjugate-exact).
  MatrixXcd h = D.cast<Complex>() + s * E.cast<Complex>();
  const Eigen::Index n_poles = order();
  for (Eigen::Index n = 0; n < n_poles; ++n) {
    const Complex a = poles[n];
    if (a.imag() != 0.0 && n + 1 < n_poles) {
      const Complex u = detail::reciprocal(s - a);
      const Complex v = detail::reciprocal(s - poles[n + 1]);
      for (Eigen::Index c = 0; c < cols; ++c) {
        for (Eigen::Index r = 0; r < rows; ++r) {
          h(r, c) += residues[static_cast<std::size_t>(n)](r, c) * u +
                     residues[static_cast<std::size_t>(n + 1)](r, c) * v;
        }
      }
      ++n;
    } else {
      const Complex u = detail::reciprocal(s - a);
      h += residues[static_cast<std::size_t>(n)] * u;
    }
  }
  return h;
}

bool RationalModel::isStable() const {
  for (Eigen::Index n = 0; n < order(); ++n) {
    if (!(poles[n].real() < 0.0)) return false;
  }
  return true;
}

Eigen::Index RationalModel::realPoleCount() const {
  Eigen::Index count = 0;
  for (Eigen::Index n = 0; n < order(); ++n) {
    if (poles[n].imag() == 0.0) ++count;
  }
  return count;
}

void RationalModel::validate() const {
  if (rows < 1 || cols < 1) {
    throw InputError(
        fmt::format("rational model: expected rows, cols >= 1, found {} x {}", rows, cols));
  }
  if (static_cast<Eigen::Index>(residues.size()) != order()) {
    throw InputError(
        fmt::format("rational model: expected one residue matrix per pole ({}), found {}", order(),
                    residues.size()));
  }
  const auto checkReal = [&](const MatrixXd& m, const char* name) {
    if (m.rows() != rows || m.cols() != cols) {
      throw InputError(fmt::format("rational model: {} is {} x {}, expected {} x {}", name,
                                   m.rows(), m.cols(), rows, cols));
    }
    if (!m.allFinite()) throw InputError(fmt::format("rational model: {} is not finite", name));
  };
  checkReal(D, "D");
  checkReal(E, "E");
  for (Eigen::Index n = 0; n < order(); ++n) {
    const Complex a = poles[n];
    const MatrixXcd& c = residues[static_cast<std::size_t>(n)];
    if (!std::isfinite(a.real()) || !std::isfinite(a.imag())) {
      throw InputError(fmt::format("rational model: pole {} is not finite", n + 1));
    }
    if (c.rows() != rows || c.cols() != cols || !c.allFinite()) {
      throw InputError(
          fmt::format("rational model: residue {} must be a finite {} x {} matrix, found {} x {}",
                      n + 1, rows, cols, c.rows(), c.cols()));
    }
    if (a.imag() == 0.0) {
      if (c.imag().cwiseAbs().maxCoeff() != 0.0) {
        throw InputError(
            fmt::format("rational model: pole {} is real but its residue is not", n + 1));
      }
      continue;
    }
    if (a.imag() < 0.0 || n + 1 >= order() || poles[n + 1] != std::conj(a)) {
      throw InputError(fmt::format(
          "rational model: pole {} = {}{:+}j is complex: expected it with Im > 0 followed by "
          "its exact conjugate",
          n + 1, a.real(), a.imag()));
    }
    if (residues[static_cast<std::size_t>(n + 1)] != c.conjugate()) {
      throw InputError(
          fmt::format("rational model: the residues of poles {} and {} are not exact conjugates",
                      n + 1, n + 2));
    }
    ++n;
  }
}

}  // namespace lvstab::fit
