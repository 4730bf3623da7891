// lvstab fit tests — synthetic responses with known poles, written independently of the
// fitting code (plain complex arithmetic, std::complex division).
#pragma once

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/core/numeric.h"
#include "lvstab/fit/frequency_response.h"

namespace lvstab::fit::testcases {

/// A known rational response: every pole listed (pairs as both members) with its
/// residues per entry (row-major entries).
struct KnownResponse {
  Eigen::Index rows = 0;
  Eigen::Index cols = 0;
  std::vector<Complex> poles;
  std::vector<std::vector<Complex>> residues;  // [pole][entry]
  std::vector<double> d;
  std::vector<double> e;

  /// H(s), entries in row-major order.
  [[nodiscard]] VectorXcd at(Complex s) const {
    VectorXcd h(rows * cols);
    for (Eigen::Index i = 0; i < h.size(); ++i) {
      const auto iu = static_cast<std::size_t>(i);
      h[i] = d.empty() ? Complex(0.0) : Complex(d[iu]) + s * (e.empty() ? 0.0 : e[iu]);
      for (std::size_t n = 0; n < poles.size(); ++n) h[i] += residues[n][iu] / (s - poles[n]);
    }
    return h;
  }

  [[nodiscard]] FrequencyResponse sample(const VectorXd& frequency_hz) const {
    MatrixXcd h(frequency_hz.size(), rows * cols);
    for (Eigen::Index k = 0; k < frequency_hz.size(); ++k) {
      h.row(k) = at(Complex(0.0, kTwoPi * frequency_hz[k])).transpose();
    }
    return FrequencyResponse::fromHz(frequency_hz, h, rows, cols);
  }

  /// Adds a pole (and for a complex one its conjugate with conjugate residues).
  void add(Complex pole, const std::vector<Complex>& residue) {
    poles.push_back(pole);
    residues.push_back(residue);
    if (pole.imag() != 0.0) {
      poles.push_back(std::conj(pole));
      std::vector<Complex> conj_residue;
      for (const Complex& c : residue) conj_residue.push_back(std::conj(c));
      residues.push_back(conj_residue);
    }
  }
};

/// Issue 4, test case T1: 2 x 2, 6 poles, D and E.
inline KnownResponse caseT1() {
  const double w = kTwoPi;
  KnownResponse r;
  r.rows = 2;
  r.cols = 2;
  const auto scaled = [w](std::vector<Complex> v) {
    for (Complex& c : v) c *= w;
    return v;
  };
  r.add(w * Complex(-15.0, 0.0), scaled({3.0, -1.0, 0.5, 2.0}));
  r.add(w * Complex(-120.0, 0.0), scaled({10.0, 4.0, -2.0, 6.0}));
  r.add(w * Complex(-4.0, 60.0),
        scaled({Complex(1, 2), Complex(0.5, -1), Complex(-0.3, 0.8), Complex(2, -0.5)}));
  r.add(w * Complex(-12.0, 250.0),
        scaled({Complex(2, -3), Complex(-1, 1), Complex(0.7, 0.2), Complex(4, 1)}));
  r.d = {0.5, 0.1, -0.2, 1.0};
  r.e = {1e-4, 0.0, 2e-5, 5e-5};
  return r;
}

inline VectorXd linearHz(double f0, double f1, Eigen::Index count) {
  return VectorXd::LinSpaced(count, f0, f1);
}

inline VectorXd logHz(double f0, double f1, Eigen::Index count) {
  VectorXd f(count);
  for (Eigen::Index k = 0; k < count; ++k) {
    f[k] = f0 * std::pow(f1 / f0, static_cast<double>(k) / static_cast<double>(count - 1));
  }
  return f;
}

/// 18 poles (9 lightly damped pairs, 1 Hz ... 50 kHz), 1 x 2, with D: the five-decade case.
inline KnownResponse caseWideBand() {
  KnownResponse r;
  r.rows = 1;
  r.cols = 2;
  std::mt19937 rng(20260514);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int p = 0; p < 9; ++p) {
    const double f = 2.0 * std::pow(10.0, 4.3 * p / 8.0);  // 2 Hz ... 40 kHz
    const double zeta = 0.02 + 0.03 * (p % 3);
    const Complex a = kTwoPi * f * Complex(-zeta, std::sqrt(1.0 - zeta * zeta));
    const double scale = kTwoPi * f * zeta;  // peak |c / (j w - a)| ~ 1
    r.add(a, {scale * Complex(u(rng), u(rng)), scale * Complex(u(rng), u(rng))});
  }
  r.d = {0.3, -0.1};
  r.e = {0.0, 0.0};
  return r;
}

/// Complex Gaussian noise with E|n|^2 = sigma^2 (fixed seed).
inline MatrixXcd complexNoise(Eigen::Index rows, Eigen::Index cols, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma / std::sqrt(2.0));
  MatrixXcd n(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) n(i, j) = Complex(g(rng), g(rng));
  }
  return n;
}

/// Six poles (T1-like, 1 x 1) plus complex noise of 1e-3 of the RMS response, fixed seed.
inline FrequencyResponse noisySixPoles() {
  KnownResponse r;
  r.rows = 1;
  r.cols = 1;
  r.add(kTwoPi * Complex(-15.0, 0.0), {kTwoPi * Complex(3.0, 0.0)});
  r.add(kTwoPi * Complex(-120.0, 0.0), {kTwoPi * Complex(10.0, 0.0)});
  r.add(kTwoPi * Complex(-4.0, 60.0), {kTwoPi * Complex(1.0, 2.0)});
  r.add(kTwoPi * Complex(-12.0, 250.0), {kTwoPi * Complex(2.0, -3.0)});
  r.d = {1.0};
  r.e = {0.0};
  FrequencyResponse data = r.sample(linearHz(1.0, 500.0, 400));
  constexpr double kNoise = 1e-3;
  const double rms = data.samples.norm() / std::sqrt(static_cast<double>(data.sampleCount()));
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, kNoise * rms / std::sqrt(2.0));
  for (Eigen::Index i = 0; i < data.sampleCount(); ++i)
    data.samples(i, 0) += Complex(g(rng), g(rng));
  return data;
}

}  // namespace lvstab::fit::testcases
