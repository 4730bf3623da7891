// lvstab pogo — internal relaxed vector fitting (see vector_fit.h).
#include "vector_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace lvstab::pogo::detail {
namespace {

// Poles in "real layout": real poles have one column, a pair (a, conj a) two.
struct PoleSet {
  std::vector<Complex> poles;  // pair stored as a (Im > 0) followed by conj(a)
};

// Real basis of the partial fractions at the normalized samples s_i = j w_i.
// Real pole: 1/(s-a). Pair: 1/(s-a) + 1/(s-conj a), j/(s-a) - j/(s-conj a).
MatrixXcd basis(const VectorXcd& s, const std::vector<Complex>& poles) {
  const Eigen::Index n = static_cast<Eigen::Index>(poles.size());
  MatrixXcd phi(s.size(), n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Complex a = poles[static_cast<std::size_t>(k)];
    if (a.imag() == 0.0) {
      phi.col(k) = (s.array() - a).inverse();
    } else {
      const Eigen::ArrayXcd p = (s.array() - a).inverse();
      const Eigen::ArrayXcd q = (s.array() - std::conj(a)).inverse();
      phi.col(k) = p + q;
      phi.col(k + 1) = Complex(0.0, 1.0) * (p - q);
      ++k;
    }
  }
  return phi;
}

// Stacks [Re; Im] of a complex matrix.
MatrixXd realStack(const MatrixXcd& a) {
  MatrixXd out(2 * a.rows(), a.cols());
  out.topRows(a.rows()) = a.real();
  out.bottomRows(a.rows()) = a.imag();
  return out;
}

std::vector<Complex> startingPoles(int order, double w_min, double w_max) {
  std::vector<Complex> poles;
  const int pairs = order / 2;
  for (int k = 0; k < pairs; ++k) {
    const double beta =
        pairs == 1 ? 0.5 * (w_min + w_max) : w_min + (w_max - w_min) * k / (pairs - 1.0);
    const double b = std::max(beta, 1e-3 * w_max);
    poles.emplace_back(-0.01 * b, b);
    poles.emplace_back(-0.01 * b, -b);
  }
  if (order % 2 == 1) poles.emplace_back(-0.5 * (w_min + w_max), 0.0);
  return poles;
}

// Zeros of sigma(s) = d + sum c phi: eig(A - b c^T / d) in real block form.
std::vector<Complex> relocate(const std::vector<Complex>& poles, const VectorXd& c, double d) {
  const Eigen::Index n = static_cast<Eigen::Index>(poles.size());
  MatrixXd a = MatrixXd::Zero(n, n);
  VectorXd b = VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Complex p = poles[static_cast<std::size_t>(k)];
    if (p.imag() == 0.0) {
      a(k, k) = p.real();
      b(k) = 1.0;
    } else {
      a(k, k) = p.real();
      a(k, k + 1) = p.imag();
      a(k + 1, k) = -p.imag();
      a(k + 1, k + 1) = p.real();
      b(k) = 2.0;
      ++k;
    }
  }
  const MatrixXd h = a - b * c.transpose() / d;
  const Eigen::EigenSolver<MatrixXd> eig(h, false);
  std::vector<Complex> out;
  std::vector<Complex> upper;
  const double scale = std::max(1.0, h.cwiseAbs().maxCoeff());
  for (Eigen::Index k = 0; k < n; ++k) {
    Complex z = eig.eigenvalues()(k);
    if (z.real() > 0.0) z = Complex(-z.real(), z.imag());  // flip unstable poles
    if (z.real() == 0.0) z = Complex(-1e-6 * scale, z.imag());
    if (std::abs(z.imag()) <= 1e-12 * scale) {
      out.emplace_back(z.real(), 0.0);
    } else if (z.imag() > 0.0) {
      upper.push_back(z);
    }
  }
  std::sort(out.begin(), out.end(), [](Complex x, Complex y) { return x.real() > y.real(); });
  std::sort(upper.begin(), upper.end(), [](Complex x, Complex y) { return x.imag() < y.imag(); });
  for (const Complex& z : upper) {
    out.push_back(z);
    out.push_back(std::conj(z));
  }
  return out;
}

struct Identified {
  MatrixXd x;  // (order + 1) x entries: real-layout residues then D
  double worst_relative_rms = 0.0;
};

Identified identify(const MatrixXcd& phi, const MatrixXcd& h, const VectorXd& entry_norm) {
  const Eigen::Index ns = phi.rows();
  const Eigen::Index n = phi.cols();
  MatrixXcd a(ns, n + 1);
  a.leftCols(n) = phi;
  a.col(n).setOnes();
  const MatrixXd ar = realStack(a);
  const MatrixXd br = realStack(h);
  VectorXd col_scale = ar.colwise().norm().transpose();
  for (Eigen::Index k = 0; k < col_scale.size(); ++k)
    if (col_scale(k) == 0.0) col_scale(k) = 1.0;
  const MatrixXd as = ar * col_scale.cwiseInverse().asDiagonal();
  Identified out;
  out.x = col_scale.cwiseInverse().asDiagonal() * as.colPivHouseholderQr().solve(br);
  const MatrixXd err = ar * out.x - br;
  for (Eigen::Index e = 0; e < h.cols(); ++e) {
    out.worst_relative_rms =
        std::max(out.worst_relative_rms, err.col(e).norm() / std::max(entry_norm(e), 1e-300));
  }
  return out;
}

}  // namespace

MatrixXcd evaluateRational(const fit::RationalModel& model, Complex s) {
  MatrixXcd h = MatrixXcd::Zero(model.rows, model.cols);
  if (model.D.size() > 0) h += model.D.cast<Complex>();
  if (model.E.size() > 0) h += s * model.E.cast<Complex>();
  for (Eigen::Index k = 0; k < model.poles.size(); ++k) {
    h += model.residues[static_cast<std::size_t>(k)] / (s - model.poles(k));
  }
  return h;
}

VectorFitResult vectorFit(const VectorXd& omega_rad_s, const std::vector<MatrixXcd>& samples,
                          const VectorFitOptions& options) {
  const Eigen::Index ns = omega_rad_s.size();
  const Eigen::Index rows = samples.front().rows();
  const Eigen::Index cols = samples.front().cols();
  const Eigen::Index entries = rows * cols;
  const double w_scale = omega_rad_s.maxCoeff();
  const VectorXcd s = Complex(0.0, 1.0) * omega_rad_s.cast<Complex>() / w_scale;
  MatrixXcd h(ns, entries);  // column e = entry (i, j), e = i + rows * j
  for (Eigen::Index i = 0; i < ns; ++i) {
    for (Eigen::Index e = 0; e < entries; ++e) {
      h(i, e) = samples[static_cast<std::size_t>(i)](e % rows, e / rows);
    }
  }
  VectorXd entry_norm = h.colwise().norm().transpose();
  VectorXd weight(entries);
  for (Eigen::Index e = 0; e < entries; ++e) {
    weight(e) = entry_norm(e) > 0.0 ? std::sqrt(static_cast<double>(ns)) / entry_norm(e) : 0.0;
  }
  const double w_min = omega_rad_s.minCoeff() / w_scale;

  VectorFitResult best;
  best.relative_rms_error = std::numeric_limits<double>::infinity();
  const int first = options.order > 0 ? options.order : 1;
  const int last = options.order > 0 ? options.order : options.max_order;
  for (int order = first; order <= last; order += (order < 8 ? 1 : 2)) {
    ++best.orders_tried;
    std::vector<Complex> poles = startingPoles(order, w_min, 1.0);
    Identified fitted;
    int iterations = 0;
    double previous_error = std::numeric_limits<double>::infinity();
    for (int it = 0; it < options.max_iterations; ++it) {
      ++iterations;
      const MatrixXcd phi = basis(s, poles);
      const Eigen::Index n = phi.cols();
      // Per-entry QR elimination of the residue unknowns (Deschrijver et al. 2008).
      MatrixXd stacked((n + 1) * entries + 1, n + 1);
      stacked.setZero();
      VectorXd rhs = VectorXd::Zero(stacked.rows());
      for (Eigen::Index e = 0; e < entries; ++e) {
        if (weight(e) == 0.0) continue;
        MatrixXcd a(ns, 2 * n + 2);
        a.leftCols(n) = weight(e) * phi;
        a.col(n).setConstant(weight(e));
        const VectorXcd hw = weight(e) * h.col(e);
        a.middleCols(n + 1, n) = -(hw.asDiagonal() * phi);
        a.col(2 * n + 1) = -hw;
        const MatrixXd ar = realStack(a);
        const Eigen::HouseholderQR<MatrixXd> qr(ar);
        const MatrixXd r = qr.matrixQR().topRows(2 * n + 2).triangularView<Eigen::Upper>();
        stacked.middleRows(e * (n + 1), n + 1) = r.block(n + 1, n + 1, n + 1, n + 1);
      }
      // Relaxation row: Re sum_i sigma(s_i) = ns (Gustavsen 2006).
      const double relax = std::sqrt(static_cast<double>(entries));
      const Eigen::Index last_row = stacked.rows() - 1;
      stacked.block(last_row, 0, 1, n) = relax / ns * phi.real().colwise().sum();
      stacked(last_row, n) = relax;
      rhs(last_row) = relax;
      VectorXd col_scale = stacked.colwise().norm().transpose();
      for (Eigen::Index k = 0; k < col_scale.size(); ++k)
        if (col_scale(k) == 0.0) col_scale(k) = 1.0;
      const MatrixXd scaled = stacked * col_scale.cwiseInverse().asDiagonal();
      const VectorXd sol =
          col_scale.cwiseInverse().asDiagonal() * scaled.colPivHouseholderQr().solve(rhs);
      double d = sol(n);
      if (std::abs(d) < 1e-8) d = d < 0.0 ? -1e-8 : 1e-8;
      const std::vector<Complex> new_poles = relocate(poles, sol.head(n), d);
      double change = 0.0;
      if (new_poles.size() == poles.size()) {
        for (std::size_t k = 0; k < poles.size(); ++k)
          change = std::max(change, std::abs(new_poles[k] - poles[k]) / std::abs(new_poles[k]));
      } else {
        change = 1.0;
      }
      poles = new_poles;
      fitted = identify(basis(s, poles), h, entry_norm);
      const double err = fitted.worst_relative_rms;
      if (err <= 0.01 * options.tolerance || change <= options.pole_tolerance) break;
      if (it >= 4 && std::abs(previous_error - err) <= 1e-3 * err) break;
      previous_error = err;
    }
    if (fitted.worst_relative_rms < best.relative_rms_error) {
      best.relative_rms_error = fitted.worst_relative_rms;
      best.iterations = iterations;
      fit::RationalModel& m = best.model;
      m.rows = rows;
      m.cols = cols;
      m.poles.resize(static_cast<Eigen::Index>(poles.size()));
      m.residues.assign(poles.size(), MatrixXcd::Zero(rows, cols));
      m.D = MatrixXd::Zero(rows, cols);
      m.E = MatrixXd::Zero(rows, cols);
      const Eigen::Index n = static_cast<Eigen::Index>(poles.size());
      for (Eigen::Index e = 0; e < entries; ++e) m.D(e % rows, e / rows) = fitted.x(n, e);
      for (Eigen::Index k = 0; k < n; ++k) {
        const Complex a = poles[static_cast<std::size_t>(k)];
        if (a.imag() == 0.0) {
          m.poles(k) = a * w_scale;
          for (Eigen::Index e = 0; e < entries; ++e)
            m.residues[static_cast<std::size_t>(k)](e % rows, e / rows) = fitted.x(k, e) * w_scale;
        } else {
          m.poles(k) = a * w_scale;
          m.poles(k + 1) = std::conj(a) * w_scale;
          for (Eigen::Index e = 0; e < entries; ++e) {
            const Complex c = Complex(fitted.x(k, e), fitted.x(k + 1, e)) * w_scale;
            m.residues[static_cast<std::size_t>(k)](e % rows, e / rows) = c;
            m.residues[static_cast<std::size_t>(k + 1)](e % rows, e / rows) = std::conj(c);
          }
          ++k;
        }
      }
    }
    if (best.relative_rms_error <= options.tolerance) break;
  }
  best.converged = best.relative_rms_error <= options.tolerance;
  return best;
}

}  // namespace lvstab::pogo::detail
