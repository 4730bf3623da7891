#include "lvstab/fit/vector_fit.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "fit_cases.h"
#include "lvstab/core/error.h"
#include "test_support.h"

namespace lvstab::fit {
namespace {

using testcases::caseT1;
using testcases::linearHz;

/// Issue 4 targets.
constexpr double kT1RelativeRms = 1e-12;
constexpr double kT1PoleRelative = 1e-10;
constexpr double kT1ResidueRelative = 1e-9;
constexpr double kWideBandRelativeRms = 1e-11;
/// The fit residual must lie within 5 % of the noise level (issue 4).
constexpr double kNoiseLevelFraction = 0.05;

/// Relative distance of every true pole to the nearest fitted pole.
double worstPoleError(const std::vector<Complex>& truth, const VectorXcd& fitted) {
  double worst = 0.0;
  for (const Complex& a : truth) {
    double best = 1e300;
    for (Eigen::Index n = 0; n < fitted.size(); ++n) best = std::min(best, std::abs(fitted[n] - a));
    worst = std::max(worst, best / std::abs(a));
  }
  return worst;
}

TEST(VectorFit, T1RecoversPolesAndResponseWithinThreeIterations) {
  const testcases::KnownResponse truth = caseT1();
  const FrequencyResponse data = truth.sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  options.max_iterations = 3;
  const VectorFitResult result = vectorFit(data, options);
  EXPECT_LE(result.summary.iterations, 3);
  EXPECT_LT(result.summary.relative_rms_error, kT1RelativeRms);
  EXPECT_LT(worstPoleError(truth.poles, result.model.poles), kT1PoleRelative);
}

TEST(VectorFit, T1DefaultOptionsConverge) {
  const testcases::KnownResponse truth = caseT1();
  const FrequencyResponse data = truth.sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  const VectorFitResult result = vectorFit(data, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
  EXPECT_LT(result.summary.relative_rms_error, kT1RelativeRms);
  EXPECT_LT(result.summary.worst_relative_error, 10 * kT1RelativeRms);
  EXPECT_LT(worstPoleError(truth.poles, result.model.poles), kT1PoleRelative);
  EXPECT_TRUE(result.model.isStable());
  EXPECT_EQ(result.model.realPoleCount(), 2);
  EXPECT_NO_THROW(result.model.validate());
  // Residues, D and E against the generator.
  for (std::size_t n = 0; n < truth.poles.size(); ++n) {
    Eigen::Index best = 0;
    for (Eigen::Index m = 1; m < result.model.order(); ++m) {
      if (std::abs(result.model.poles[m] - truth.poles[n]) <
          std::abs(result.model.poles[best] - truth.poles[n]))
        best = m;
    }
    for (Eigen::Index e = 0; e < 4; ++e) {
      EXPECT_TRUE(testing::relativelyNear(
          result.model.residues[static_cast<std::size_t>(best)](e / 2, e % 2),
          truth.residues[n][static_cast<std::size_t>(e)], kT1ResidueRelative, kTwoPi));
    }
  }
  for (Eigen::Index e = 0; e < 4; ++e) {
    EXPECT_NEAR(result.model.D(e / 2, e % 2), truth.d[static_cast<std::size_t>(e)], 1e-9);
    EXPECT_NEAR(result.model.E(e / 2, e % 2), truth.e[static_cast<std::size_t>(e)], 1e-13);
  }
  // The summary's error agrees with an independent evaluation of the model.
  double diff2 = 0.0;
  double norm2 = 0.0;
  for (Eigen::Index k = 0; k < data.sampleCount(); ++k) {
    const MatrixXcd fitted = result.model.evaluate(data.s[k]);
    const VectorXcd exact = truth.at(data.s[k]);
    for (Eigen::Index e = 0; e < 4; ++e) {
      diff2 += std::norm(fitted(e / 2, e % 2) - exact[e]);
      norm2 += std::norm(exact[e]);
    }
  }
  EXPECT_LT(std::sqrt(diff2 / norm2), kT1RelativeRms);
}

TEST(VectorFit, T1WithNoiseFitsToTheNoiseLevel) {
  const testcases::KnownResponse truth = caseT1();
  const FrequencyResponse clean = truth.sample(linearHz(1.0, 500.0, 200));
  const double rms_h = clean.samples.norm() / std::sqrt(static_cast<double>(clean.samples.size()));
  const double sigma = 1e-3 * rms_h;
  FrequencyResponse noisy = clean;
  noisy.samples += testcases::complexNoise(clean.samples.rows(), clean.samples.cols(), sigma, 4u);
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  const VectorFitResult result = vectorFit(noisy, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
  // The realized noise level of this draw, then the fit's RMS residual against it.
  const double noise_rms =
      (noisy.samples - clean.samples).norm() / std::sqrt(static_cast<double>(clean.samples.size()));
  EXPECT_NEAR(result.summary.rms_error / noise_rms, 1.0, kNoiseLevelFraction)
      << result.summary.fullReport();
  EXPECT_NEAR(result.summary.rms_error / sigma, 1.0, kNoiseLevelFraction);
  // Not overfitted: the fit is closer to the clean response than the noise is.
  const MatrixXcd fitted = evaluateAtSamples(result.model, clean.s);
  const double clean_error =
      (fitted - clean.samples).norm() / std::sqrt(static_cast<double>(clean.samples.size()));
  EXPECT_LT(clean_error, 0.5 * noise_rms);
  EXPECT_LT(worstPoleError(truth.poles, result.model.poles), 1e-2);
}

TEST(VectorFit, EighteenPolesOverFiveDecades) {
  const testcases::KnownResponse truth = testcases::caseWideBand();
  const FrequencyResponse data = truth.sample(testcases::logHz(1.0, 1e5, 100));
  VectorFitOptions options;
  options.order = 18;
  options.asymptote = Asymptote::kD;
  const VectorFitResult result = vectorFit(data, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
  EXPECT_LT(result.summary.relative_rms_error, kWideBandRelativeRms) << result.summary.fullReport();
  EXPECT_LT(worstPoleError(truth.poles, result.model.poles), 1e-8);
}

TEST(VectorFit, AFitDoesNotDependOnTheFitsBeforeItOnItsThread) {
  // The fit's matrices are kept per thread from one fit to the next (vector_fit.cpp,
  // FitterWorkspace): T1 fitted, then the wide-band case (other sizes, other weights) and a
  // larger T1 order, then T1 again gives the first fit bit for bit.
  const FrequencyResponse t1 = caseT1().sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  const VectorFitResult first = vectorFit(t1, options);
  VectorFitOptions wide;
  wide.order = 18;
  wide.asymptote = Asymptote::kD;
  wide.weighting = Weighting::kInverseMagnitude;
  (void)vectorFit(testcases::caseWideBand().sample(testcases::logHz(1.0, 1e5, 100)), wide);
  VectorFitOptions larger = options;
  larger.order = 10;
  (void)vectorFit(t1, larger);
  const VectorFitResult again = vectorFit(t1, options);
  ASSERT_EQ(again.model.poles.size(), first.model.poles.size());
  for (Eigen::Index n = 0; n < first.model.poles.size(); ++n) {
    EXPECT_EQ(again.model.poles[n], first.model.poles[n]);
    const auto un = static_cast<std::size_t>(n);
    EXPECT_TRUE((again.model.residues[un].array() == first.model.residues[un].array()).all());
  }
  EXPECT_TRUE((again.model.D.array() == first.model.D.array()).all());
  EXPECT_TRUE((again.model.E.array() == first.model.E.array()).all());
  EXPECT_EQ(again.summary.relative_rms_error, first.summary.relative_rms_error);
  EXPECT_EQ(again.summary.residue_condition_number, first.summary.residue_condition_number);
  EXPECT_EQ(again.summary.iterations, first.summary.iterations);
}

TEST(VectorFit, UnderOrderedFitConvergesAndSaysTheTargetIsMissed) {
  const FrequencyResponse data = caseT1().sample(linearHz(1.0, 500.0, 200));
  for (const int order : {2, 3, 4, 5}) {
    VectorFitOptions options;
    options.order = order;
    options.asymptote = Asymptote::kDE;
    options.target_relative_rms_error = 1e-6;
    const VectorFitResult result = vectorFit(data, options);
    SCOPED_TRACE(result.summary.fullReport());
    EXPECT_EQ(result.summary.status, VectorFitStatus::kToleranceNotReached);
    EXPECT_LT(result.summary.iterations, options.max_iterations);
    EXPECT_GT(result.summary.relative_rms_error, 1e-6);
    EXPECT_NE(result.summary.message.find("above the target"), std::string::npos);
    EXPECT_TRUE(result.model.isStable());
    // No oscillation: the error of the last iterations settled.
    const std::size_t n = result.summary.history.size();
    ASSERT_GE(n, 2u);
    const double last = result.summary.history[n - 1].relative_rms_error;
    const double before = result.summary.history[n - 2].relative_rms_error;
    EXPECT_NEAR(last / before, 1.0, 1e-3);
  }
}

TEST(VectorFit, IterationCapReportsNotConverged) {
  const FrequencyResponse data = caseT1().sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  options.max_iterations = 1;
  const VectorFitResult result = vectorFit(data, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kMaxIterations);
  EXPECT_FALSE(result.summary.converged());
  EXPECT_EQ(result.summary.iterations, 1);
  EXPECT_NE(result.summary.message.find("not converged"), std::string::npos);
  EXPECT_NE(result.summary.briefReport().find("max iterations"), std::string::npos);
}

TEST(VectorFit, ConjugateSymmetryIsExact) {
  const FrequencyResponse data = caseT1().sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  const VectorFitResult result = vectorFit(data, options);
  const RationalModel& model = result.model;
  for (Eigen::Index n = 0; n < model.order(); ++n) {
    if (model.poles[n].imag() > 0.0) {
      ASSERT_LT(n + 1, model.order());
      EXPECT_EQ(model.poles[n + 1], std::conj(model.poles[n]));
      EXPECT_TRUE(model.residues[static_cast<std::size_t>(n + 1)] ==
                  model.residues[static_cast<std::size_t>(n)].conjugate());
      ++n;
    } else {
      EXPECT_EQ(model.poles[n].imag(), 0.0);
      EXPECT_EQ(model.residues[static_cast<std::size_t>(n)].imag().cwiseAbs().maxCoeff(), 0.0);
    }
  }
  for (const Complex s : {Complex(0.3, 700.0), Complex(-20.0, 1e3), Complex(5.0, -33.0)}) {
    const MatrixXcd h = model.evaluate(s);
    const MatrixXcd h_conj = model.evaluate(std::conj(s));
    EXPECT_TRUE(h_conj == h.conjugate()) << h << "\n" << h_conj;
  }
}

TEST(VectorFit, PogoShapedFourByTwo) {
  // 4 x 2 (the POGO impedance shape), 8 entries, poles shared.
  testcases::KnownResponse truth;
  truth.rows = 4;
  truth.cols = 2;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto randomResidues = [&](bool complex_values, double scale) {
    std::vector<Complex> r;
    for (int e = 0; e < 8; ++e) r.push_back(scale * Complex(u(rng), complex_values ? u(rng) : 0.0));
    return r;
  };
  truth.add(kTwoPi * Complex(-3.0, 0.0), randomResidues(false, 20.0));
  truth.add(kTwoPi * Complex(-1.5, 18.0), randomResidues(true, 20.0));
  truth.add(kTwoPi * Complex(-4.0, 45.0), randomResidues(true, 40.0));
  truth.add(kTwoPi * Complex(-9.0, 110.0), randomResidues(true, 60.0));
  truth.d = {1, 2, 3, 4, 5, 6, 7, 8};
  truth.e = {0, 0, 0, 0, 0, 0, 0, 0};
  const FrequencyResponse data = truth.sample(linearHz(0.5, 150.0, 300));
  VectorFitOptions options;
  options.order = 7;
  const VectorFitResult result = vectorFit(data, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
  EXPECT_LT(result.summary.relative_rms_error, 1e-12);
  EXPECT_LT(worstPoleError(truth.poles, result.model.poles), 1e-10);
  EXPECT_EQ(result.model.rows, 4);
  EXPECT_EQ(result.model.cols, 2);
  EXPECT_EQ(result.summary.entry_relative_rms_error.size(), 8);
}

TEST(VectorFit, AsymptoteOptions) {
  testcases::KnownResponse truth = caseT1();
  const VectorXd f = linearHz(1.0, 500.0, 200);
  {  // strictly proper data, no asymptote
    testcases::KnownResponse proper = truth;
    proper.d.clear();
    proper.e.clear();
    VectorFitOptions options;
    options.asymptote = Asymptote::kNone;
    const VectorFitResult result = vectorFit(proper.sample(f), options);
    EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
    EXPECT_LT(result.summary.relative_rms_error, kT1RelativeRms);
    EXPECT_EQ(result.model.D.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(result.model.E.cwiseAbs().maxCoeff(), 0.0);
  }
  {  // D only
    testcases::KnownResponse with_d = truth;
    with_d.e = {0.0, 0.0, 0.0, 0.0};
    VectorFitOptions options;
    options.asymptote = Asymptote::kD;
    const VectorFitResult result = vectorFit(with_d.sample(f), options);
    EXPECT_LT(result.summary.relative_rms_error, kT1RelativeRms) << result.summary.fullReport();
    EXPECT_EQ(result.model.E.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_NEAR(result.model.D(1, 1), 1.0, 1e-9);
  }
  {  // data with E fitted without E: cannot be exact
    VectorFitOptions options;
    options.asymptote = Asymptote::kNone;
    options.target_relative_rms_error = 1e-8;
    const VectorFitResult result = vectorFit(truth.sample(f), options);
    EXPECT_GT(result.summary.relative_rms_error, 1e-6);
    EXPECT_EQ(result.summary.status, VectorFitStatus::kToleranceNotReached);
  }
}

TEST(VectorFit, WeightingOptions) {
  const FrequencyResponse data = caseT1().sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions base;
  base.asymptote = Asymptote::kDE;
  {  // inverse magnitude (per-entry weights path)
    VectorFitOptions options = base;
    options.weighting = Weighting::kInverseMagnitude;
    const VectorFitResult result = vectorFit(data, options);
    EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
    EXPECT_LT(result.summary.relative_rms_error, kT1RelativeRms);
  }
  {  // the shared-basis path and the per-entry path solve the same problem
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    FrequencyResponse noisy = data;
    noisy.samples += testcases::complexNoise(data.samples.rows(), data.samples.cols(), 0.05, 9u);
    VectorXd w(data.sampleCount());
    for (Eigen::Index k = 0; k < w.size(); ++k) w[k] = u(rng);
    VectorFitOptions common = base;
    common.weighting = Weighting::kUser;
    common.user_weights = w;
    common.max_iterations = 5;
    VectorFitOptions per_entry = common;
    per_entry.user_weights = w.replicate(1, 4);
    const VectorFitResult a = vectorFit(noisy, common);
    const VectorFitResult b = vectorFit(noisy, per_entry);
    EXPECT_TRUE(testing::matricesNear(MatrixXcd(a.model.poles), MatrixXcd(b.model.poles), 1e-9,
                                      testing::Tolerance::kRelative));
    EXPECT_TRUE(testing::matricesNear(a.model.residues[3], b.model.residues[3], 1e-8,
                                      testing::Tolerance::kRelative));
    EXPECT_NEAR(a.summary.rms_error, b.summary.rms_error, 1e-9 * a.summary.rms_error);
  }
}

TEST(VectorFit, NonRelaxedFormulationAlsoConverges) {
  const testcases::KnownResponse truth = caseT1();
  const FrequencyResponse data = truth.sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.asymptote = Asymptote::kDE;
  options.relaxed = false;
  const VectorFitResult result = vectorFit(data, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged) << result.summary.fullReport();
  EXPECT_LT(result.summary.relative_rms_error, kT1RelativeRms);
  EXPECT_LT(worstPoleError(truth.poles, result.model.poles), kT1PoleRelative);
  for (const VectorFitIteration& it : result.summary.history) EXPECT_EQ(it.sigma_constant, 1.0);
}

TEST(VectorFit, UnstablePolesAreFlippedUnlessAsked) {
  testcases::KnownResponse truth;
  truth.rows = 1;
  truth.cols = 1;
  truth.add(kTwoPi * Complex(-2.0, 30.0), {Complex(5.0, 1.0)});
  truth.add(kTwoPi * Complex(3.0, 80.0), {Complex(8.0, -2.0)});  // unstable pair
  truth.d = {0.2};
  truth.e = {0.0};
  const FrequencyResponse data = truth.sample(linearHz(1.0, 150.0, 150));
  VectorFitOptions options;
  options.order = 4;
  const VectorFitResult stable = vectorFit(data, options);
  EXPECT_TRUE(stable.model.isStable());
  EXPECT_GT(stable.summary.relative_rms_error, 1e-6);  // a stable model cannot match it
  options.enforce_stable_poles = false;
  const VectorFitResult free = vectorFit(data, options);
  EXPECT_FALSE(free.model.isStable());
  EXPECT_LT(free.summary.relative_rms_error, kT1RelativeRms) << free.summary.fullReport();
  EXPECT_LT(worstPoleError(truth.poles, free.model.poles), kT1PoleRelative);
}

TEST(VectorFit, UserInitialPoles) {
  const testcases::KnownResponse truth = caseT1();
  const FrequencyResponse data = truth.sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.asymptote = Asymptote::kDE;
  options.initial_poles =
      initialPoles(6, kTwoPi * 10.0, kTwoPi * 400.0, InitialPoleSpacing::kLogarithmic, 0.05);
  const VectorFitResult result = vectorFit(data, options);
  EXPECT_EQ(result.summary.status, VectorFitStatus::kConverged);
  EXPECT_LT(result.summary.relative_rms_error, kT1RelativeRms);
}

TEST(InitialPoles, GustavsenRecipe) {
  const VectorXcd lin = initialPoles(6, 10.0, 1000.0, InitialPoleSpacing::kLinear, 0.01);
  ASSERT_EQ(lin.size(), 6);
  EXPECT_EQ(lin[0], Complex(-0.1, 10.0));
  EXPECT_EQ(lin[1], Complex(-0.1, -10.0));
  EXPECT_DOUBLE_EQ(lin[2].imag(), 505.0);
  EXPECT_DOUBLE_EQ(lin[4].imag(), 1000.0);
  const VectorXcd log = initialPoles(5, 10.0, 1000.0, InitialPoleSpacing::kLogarithmic, 0.01);
  ASSERT_EQ(log.size(), 5);
  EXPECT_DOUBLE_EQ(log[0].real(), -100.0);  // the real pole at the geometric middle
  EXPECT_EQ(log[0].imag(), 0.0);
  EXPECT_DOUBLE_EQ(log[1].imag(), 10.0);
  EXPECT_DOUBLE_EQ(log[3].imag(), 1000.0);
  EXPECT_DOUBLE_EQ(log[3].real(), -10.0);
  // kAuto: logarithmic from a ratio of 1000 up.
  EXPECT_DOUBLE_EQ(initialPoles(6, 1.0, 1000.0, InitialPoleSpacing::kAuto)[2].imag(),
                   std::sqrt(1000.0));
  EXPECT_DOUBLE_EQ(initialPoles(6, 1.0, 999.0, InitialPoleSpacing::kAuto)[2].imag(), 500.0);
  EXPECT_THROW((void)initialPoles(0, 1.0, 2.0, InitialPoleSpacing::kAuto), InputError);
  EXPECT_THROW((void)initialPoles(2, 3.0, 2.0, InitialPoleSpacing::kAuto), InputError);
}

// --- bad input -------------------------------------------------------------------------

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(VectorFitInput, BadSamplesHaveClearMessages) {
  const FrequencyResponse good = caseT1().sample(linearHz(1.0, 500.0, 200));
  const VectorXd f = good.frequencyHz();
  {
    MatrixXcd h = good.samples;
    h(7, 2) = Complex(std::nan(""), 0.0);
    const std::string m = messageOf([&] { (void)FrequencyResponse::fromHz(f, h, 2, 2); });
    EXPECT_NE(m.find("sample 8"), std::string::npos) << m;
    EXPECT_NE(m.find("entry (2,1)"), std::string::npos) << m;
    EXPECT_NE(m.find("finite"), std::string::npos) << m;
  }
  {
    MatrixXcd h = good.samples;
    h(0, 0) = Complex(0.0, std::numeric_limits<double>::infinity());
    const std::string m = messageOf([&] { (void)FrequencyResponse::fromHz(f, h, 2, 2); });
    EXPECT_NE(m.find("sample 1 "), std::string::npos) << m;
    EXPECT_NE(m.find("inf"), std::string::npos) << m;
  }
  {
    VectorXd dup = f;
    dup[10] = dup[9];
    const std::string m =
        messageOf([&] { (void)FrequencyResponse::fromHz(dup, good.samples, 2, 2); });
    EXPECT_NE(m.find("strictly increasing"), std::string::npos) << m;
    EXPECT_NE(m.find("sample 11"), std::string::npos) << m;
    EXPECT_NE(m.find("duplicates"), std::string::npos) << m;
  }
  {
    VectorXd unsorted = f;
    std::swap(unsorted[3], unsorted[4]);
    const std::string m =
        messageOf([&] { (void)FrequencyResponse::fromHz(unsorted, good.samples, 2, 2); });
    EXPECT_NE(m.find("sample 5"), std::string::npos) << m;
    EXPECT_NE(m.find("is below"), std::string::npos) << m;
  }
  {
    const std::string m =
        messageOf([&] { (void)FrequencyResponse::fromHz(f, good.samples, 2, 3); });
    EXPECT_NE(m.find("expected 200 x 6"), std::string::npos) << m;
  }
  {
    VectorXd negative = f;
    negative[0] = -1.0;
    const std::string m =
        messageOf([&] { (void)FrequencyResponse::fromHz(negative, good.samples, 2, 2); });
    EXPECT_NE(m.find(">= 0"), std::string::npos) << m;
  }
  {
    VectorXcd s = good.s;
    s[2] += Complex(1.0, 0.0);
    const std::string m =
        messageOf([&] { (void)FrequencyResponse::fromLaplace(s, good.samples, 2, 2); });
    EXPECT_NE(m.find("imaginary axis"), std::string::npos) << m;
  }
}

TEST(VectorFitInput, TooFewSamplesForTheUnknowns) {
  const FrequencyResponse data = caseT1().sample(linearHz(1.0, 500.0, 7));
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  EXPECT_EQ(minimumSampleCount(6, Asymptote::kDE), 8);
  const std::string m = messageOf([&] { (void)vectorFit(data, options); });
  EXPECT_NE(m.find("need at least 8 frequency samples, found 7"), std::string::npos) << m;
  options.asymptote = Asymptote::kNone;
  EXPECT_EQ(minimumSampleCount(6, Asymptote::kNone), 7);
  EXPECT_NO_THROW((void)vectorFit(data, options));
}

TEST(VectorFitInput, OptionsNameTheOption) {
  const FrequencyResponse data = caseT1().sample(linearHz(1.0, 500.0, 50));
  const auto messageFor = [&](const std::function<void(VectorFitOptions&)>& change) {
    VectorFitOptions options;
    change(options);
    return messageOf([&] { (void)vectorFit(data, options); });
  };
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.order = 0;
            }).find("VectorFitOptions.order: expected >= 1, found 0"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.max_iterations = 0;
            }).find("VectorFitOptions.max_iterations"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.pole_tolerance = 0.0;
            }).find("VectorFitOptions.pole_tolerance: expected a value in (0, 1), found 0"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.target_relative_rms_error = -1.0;
            }).find("VectorFitOptions.target_relative_rms_error"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.initial_damping = 1.5;
            }).find("VectorFitOptions.initial_damping"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.weighting = Weighting::kUser;
              o.user_weights = MatrixXd::Ones(49, 1);
            }).find("VectorFitOptions.user_weights: expected 50 x 1 or 50 x 4"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.weighting = Weighting::kUser;
              o.user_weights = MatrixXd::Ones(50, 1);
              o.user_weights(3, 0) = -1.0;
            }).find("user_weights(3, 0): expected a positive finite weight"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.user_weights = MatrixXd::Ones(50, 1);
            }).find("weighting is not Weighting::kUser"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.order = 2;
              o.initial_poles = VectorXcd(2);
              o.initial_poles << Complex(-1.0, 5.0), Complex(-1.0, 5.0);
            }).find("initial_poles[0]: expected a complex pole with Im > 0 followed by"),
            std::string::npos);
  EXPECT_NE(messageFor([](VectorFitOptions& o) {
              o.order = 3;
              o.initial_poles = VectorXcd::Constant(2, Complex(-1.0, 0.0));
            }).find("initial_poles: expected 3 poles"),
            std::string::npos);
}

TEST(VectorFitInput, ZeroResponseIsRejected) {
  const FrequencyResponse data =
      FrequencyResponse::fromHz(linearHz(1.0, 10.0, 20), MatrixXcd::Zero(20, 1), 1, 1);
  EXPECT_NE(
      messageOf([&] { (void)vectorFit(data, VectorFitOptions{}); }).find("every sample is zero"),
      std::string::npos);
}

}  // namespace
}  // namespace lvstab::fit

namespace lvstab::fit {
namespace {

TEST(VectorFit, OverOrderedFitsStopOnceExact) {
  const FrequencyResponse data = caseT1().sample(linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.order = 10;
  options.asymptote = Asymptote::kDE;
  // Without a target: the surplus poles wander but the error sits at rounding level.
  const VectorFitResult exact = vectorFit(data, options);
  EXPECT_EQ(exact.summary.status, VectorFitStatus::kConverged) << exact.summary.fullReport();
  EXPECT_LT(exact.summary.relative_rms_error, kT1RelativeRms);
  EXPECT_LT(exact.summary.iterations, options.max_iterations);
  // With a target: stops once two successive pole sets meet it.
  options.target_relative_rms_error = 1e-8;
  const VectorFitResult target = vectorFit(data, options);
  EXPECT_EQ(target.summary.status, VectorFitStatus::kConverged) << target.summary.fullReport();
  EXPECT_LT(target.summary.relative_rms_error, 1e-8);
  EXPECT_NE(target.summary.message.find("below the target"), std::string::npos)
      << target.summary.message;
}

}  // namespace
}  // namespace lvstab::fit

namespace lvstab::fit {
namespace {

// Issue 17: "ill-conditioned" only when the conditioning costs accuracy. T1 fitted with the
// residues of 12 pairs in two clusters of nearly coincident pairs (residue condition number
// ~1e16): the model evaluated with the reported residues is measurably worse than the
// least-squares residual (~1.7x here). With the default max_accuracy_loss (10) the model is
// usable, its error reported; with a limit below that loss it is ill-conditioned.
TEST(VectorFitStatus, ClusteredPolesLoseAccuracyAndAreIllConditioned) {
  const FrequencyResponse data = testcases::caseT1().sample(testcases::linearHz(1.0, 500.0, 200));
  constexpr int kPairs = 12;
  constexpr double kClusterSpacing = 1e-9;  // relative spacing of the pairs of a cluster
  VectorXcd poles(2 * kPairs);
  for (int p = 0; p < kPairs; ++p) {
    const double f_hz = (p < kPairs / 2 ? 60.0 : 250.0) * (1.0 + kClusterSpacing * (p % 6));
    const Complex a = kTwoPi * f_hz * Complex(-0.05, 1.0);
    poles[2 * p] = a;
    poles[2 * p + 1] = std::conj(a);
  }
  VectorFitOptions options;
  options.order = 2 * kPairs;
  options.asymptote = Asymptote::kDE;
  options.initial_poles = poles;
  const VectorFitResult usable = fitResidues(data, options);
  const VectorFitSummary& u = usable.summary;
  EXPECT_GT(u.residue_condition_number, options.max_condition_number) << u.fullReport();
  const double loss = u.evaluated_relative_error / u.claimed_relative_error;
  ASSERT_GT(loss, 1.2) << u.fullReport();
  ASSERT_LT(loss, options.max_accuracy_loss) << u.fullReport();
  EXPECT_EQ(u.status, VectorFitStatus::kConverged) << u.fullReport();
  EXPECT_NE(u.message.find("accuracy kept"), std::string::npos) << u.message;
  options.max_accuracy_loss = 1.1;
  const VectorFitSummary s = fitResidues(data, options).summary;
  EXPECT_EQ(s.status, VectorFitStatus::kIllConditioned) << s.fullReport();
  EXPECT_FALSE(s.usable());
  EXPECT_NE(s.message.find("ill-conditioned"), std::string::npos) << s.message;
}

// A well-conditioned exact fit: the reported model's error equals the claimed one to rounding.
TEST(VectorFitStatus, ExactFitKeepsItsClaimedAccuracy) {
  const FrequencyResponse data = testcases::caseT1().sample(testcases::linearHz(1.0, 500.0, 200));
  VectorFitOptions options;
  options.order = 6;
  options.asymptote = Asymptote::kDE;
  const VectorFitResult result = vectorFit(data, options);
  constexpr double kRounding = 1e-12;
  EXPECT_LT(result.summary.evaluated_relative_error, kRounding) << result.summary.fullReport();
  EXPECT_TRUE(result.summary.usable());
  EXPECT_EQ(result.summary.iteration == IterationOutcome::kPolesSettled ||
                result.summary.iteration == IterationOutcome::kErrorSettled,
            true)
      << toString(result.summary.iteration);
}

}  // namespace
}  // namespace lvstab::fit
