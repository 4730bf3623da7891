#include "lvstab/fit/sampled_fit.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "fit_cases.h"
#include "lvstab/core/error.h"
#include "test_support.h"

namespace lvstab::fit {
namespace {

/// Rounding of a_n c_n and of sum c_n only.
constexpr double kConversionRelative = 1e-13;

/// A model with real and paired poles, D, no E (what a fit of R(s)/s gives).
RationalModel modelWithoutE() {
  RationalModel h;
  h.rows = 2;
  h.cols = 1;
  h.poles.resize(5);
  h.poles << Complex(-30.0, 0.0), Complex(-5.0, 120.0), Complex(-5.0, -120.0),
      Complex(-40.0, 900.0), Complex(-40.0, -900.0);
  const auto m = [](Complex a, Complex b) {
    MatrixXcd c(2, 1);
    c << a, b;
    return c;
  };
  h.residues = {m(3.0, -2.0), m(Complex(1, 2), Complex(-0.5, 0.25)),
                m(Complex(1, -2), Complex(-0.5, -0.25)), m(Complex(4, -1), Complex(2, 3)),
                m(Complex(4, 1), Complex(2, -3))};
  h.D = MatrixXd(2, 1);
  h.D << 0.7, -1.2;
  h.E = MatrixXd::Zero(2, 1);
  return h;
}

TEST(MultiplyByS, IsExactAgainstDirectEvaluation) {
  const RationalModel h = modelWithoutE();
  const RationalModel r = multiplyByS(h);
  EXPECT_NO_THROW(r.validate());
  // Eq. 13 form: D' = sum c (real), E' = D.
  EXPECT_DOUBLE_EQ(r.D(0, 0), 3.0 + 2.0 * 1.0 + 2.0 * 4.0);
  EXPECT_DOUBLE_EQ(r.D(1, 0), -2.0 + 2.0 * -0.5 + 2.0 * 2.0);
  EXPECT_TRUE(r.E == h.D);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2000.0, 2000.0);
  for (int i = 0; i < 50; ++i) {
    const Complex s(0.1 * u(rng), u(rng));
    const MatrixXcd expected = s * h.evaluate(s);
    EXPECT_TRUE(testing::matricesNear(r.evaluate(s), expected, kConversionRelative,
                                      testing::Tolerance::kRelative));
  }
  RationalModel with_e = h;
  with_e.E(0, 0) = 1e-3;
  EXPECT_THROW((void)multiplyByS(with_e), InputError);
}

TEST(BandSampling, DensityAndValidation) {
  BandSampling band;
  band.fmin_hz = 1.0;
  band.fmax_hz = 1000.0;
  const VectorXd f = band.frequenciesHz();
  EXPECT_EQ(f.size(), 601);  // 3 decades x 200 + 1
  EXPECT_EQ(f[0], 1.0);
  EXPECT_EQ(f[f.size() - 1], 1000.0);
  EXPECT_NEAR(f[1] / f[0], std::pow(10.0, 1.0 / 200.0), 1e-12);
  band.fmax_hz = 2.0;
  EXPECT_EQ(band.frequenciesHz().size(), 200);  // min_samples
  band.spacing = FrequencySpacing::kLinear;
  band.fmin_hz = 0.0;
  EXPECT_EQ(band.frequenciesHz().size(), 200);
  band.spacing = FrequencySpacing::kLogarithmic;
  try {
    (void)band.frequenciesHz();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("BandSampling.fmin_hz: expected a finite frequency > 0"),
              std::string::npos)
        << e.what();
  }
  const BandSampling margin = BandSampling::withMargin(2.0, 100.0, 0.25);
  EXPECT_DOUBLE_EQ(margin.fmin_hz, 1.6);
  EXPECT_DOUBLE_EQ(margin.fmax_hz, 125.0);
}

TEST(SampledFit, FitsACallable) {
  const testcases::KnownResponse truth = testcases::caseT1();
  const MatrixFunction f = [&](Complex s) {
    const VectorXcd h = truth.at(s);
    MatrixXcd m(2, 2);
    m << h[0], h[1], h[2], h[3];
    return m;
  };
  BandSampling band;
  band.fmin_hz = 1.0;
  band.fmax_hz = 500.0;
  VectorFitOptions options;
  options.asymptote = Asymptote::kDE;
  const VectorFitResult result = fitFunction(f, band, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
  EXPECT_LT(result.summary.relative_rms_error, 1e-12);
  const Complex s(0.0, kTwoPi * 77.0);
  EXPECT_TRUE(
      testing::matricesNear(result.model.evaluate(s), f(s), 1e-11, testing::Tolerance::kRelative));
}

TEST(SampledFit, BadFunctionsAreInputErrors) {
  BandSampling band;
  band.fmin_hz = 1.0;
  band.fmax_hz = 10.0;
  const MatrixFunction ragged = [](Complex s) {
    return s.imag() > 30.0 ? MatrixXcd::Ones(2, 2) : MatrixXcd::Ones(2, 1);
  };
  EXPECT_THROW((void)sampleFunction(ragged, band), InputError);
  const MatrixFunction nan = [](Complex s) {
    MatrixXcd m = MatrixXcd::Ones(1, 1);
    if (s.imag() > 30.0) m(0, 0) = std::nan("");
    return m;
  };
  EXPECT_THROW((void)sampleFunction(nan, band), InputError);
}

/// A 4 x 2 "impedance" R(s) = s H(s) with H of known poles: fitted through R/s, rebuilt.
TEST(FitThroughS, RebuildsTheImpedanceInEquation13Form) {
  testcases::KnownResponse h;
  h.rows = 4;
  h.cols = 2;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto res = [&](double scale) {
    std::vector<Complex> v;
    for (int e = 0; e < 8; ++e) v.push_back(scale * Complex(u(rng), u(rng)));
    return v;
  };
  h.add(kTwoPi * Complex(-0.8, 12.0), res(30.0));
  h.add(kTwoPi * Complex(-2.5, 40.0), res(80.0));
  h.add(kTwoPi * Complex(-6.0, 95.0), res(200.0));
  std::vector<Complex> real_residue;
  for (int e = 0; e < 8; ++e) real_residue.emplace_back(50.0 * u(rng), 0.0);
  h.add(Complex(-kTwoPi * 20.0, 0.0), real_residue);
  h.d = {1, -2, 3, 0.5, -1, 2, 0.25, 4};
  h.e = {0, 0, 0, 0, 0, 0, 0, 0};
  const MatrixFunction r = [&](Complex s) {
    const VectorXcd v = h.at(s);
    MatrixXcd m(4, 2);
    for (Eigen::Index e = 0; e < 8; ++e) m(e / 2, e % 2) = s * v[e];
    return m;
  };
  const BandSampling band = BandSampling::withMargin(1.0, 150.0);
  VectorFitOptions options;
  options.order = 7;
  options.asymptote = Asymptote::kD;
  const FitThroughS fitted = fitThroughS(r, band, options);
  EXPECT_EQ(fitted.summary.status, VectorFitStatus::kConverged) << fitted.summary.fullReport();
  EXPECT_LT(fitted.relative_rms_error, 1e-11);
  EXPECT_LT(fitted.worst_relative_error, 1e-10);
  EXPECT_EQ(fitted.relative_error.size(), fitted.frequency_hz.size());
  EXPECT_NO_THROW(fitted.model.validate());
  // Eq. 13: E' is the D of the R/s fit, D' = sum of its residues.
  EXPECT_TRUE(testing::matricesNear(
      fitted.model.E, MatrixXd(Eigen::Map<const MatrixXd>(h.d.data(), 2, 4).transpose()), 1e-9,
      testing::Tolerance::kRelative));
  for (const double f_hz : {3.0, 33.3, 140.0}) {
    const Complex s(0.0, kTwoPi * f_hz);
    EXPECT_TRUE(testing::matricesNear(fitted.model.evaluate(s), r(s), 1e-10,
                                      testing::Tolerance::kRelative));
  }
  // The fit's own error over frequency agrees with that of R (same relative error).
  EXPECT_NEAR(fitted.relative_rms_error, fitted.summary.relative_rms_error,
              1e-3 * fitted.summary.relative_rms_error + 1e-15);

  OrderSelectionOptions selection;
  selection.target_relative_rms_error = 1e-8;
  selection.fit.asymptote = Asymptote::kD;
  const FitThroughS chosen = fitThroughSToTolerance(r, band, selection);
  EXPECT_EQ(chosen.model.order(), 7) << chosen.order_reason;
  EXPECT_LT(chosen.relative_rms_error, 1e-8);
  EXPECT_FALSE(chosen.order_reason.empty());

  options.asymptote = Asymptote::kDE;
  EXPECT_THROW((void)fitThroughS(r, band, options), InputError);
}

}  // namespace
}  // namespace lvstab::fit
