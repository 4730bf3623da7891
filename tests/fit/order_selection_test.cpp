#include "lvstab/fit/order_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "fit_cases.h"
#include "lvstab/core/error.h"

namespace lvstab::fit {
namespace {

constexpr double kTarget = 1e-10;

FrequencyResponse t1Data() {
  return testcases::caseT1().sample(testcases::linearHz(1.0, 500.0, 200));
}

TEST(OrderSelection, FindsTheTrueOrderOfT1ByGrowing) {
  OrderSelectionOptions options;
  options.target_relative_rms_error = kTarget;
  options.initial_order = 2;
  options.fit.asymptote = Asymptote::kDE;
  const OrderSelectionResult result = selectOrder(t1Data(), options);
  EXPECT_EQ(result.order, 6) << result.fullReport();
  EXPECT_TRUE(result.target_reached);
  EXPECT_LT(result.fit.summary.relative_rms_error, kTarget);
  EXPECT_EQ(result.fit.summary.status, VectorFitStatus::kConverged);
  // Why: the next smaller model was tried and failed.
  EXPECT_NE(result.reason.find("order 6 meets the target"), std::string::npos) << result.reason;
  EXPECT_NE(result.reason.find("order 5"), std::string::npos) << result.reason;
  EXPECT_NE(result.reason.find("does not"), std::string::npos) << result.reason;
  ASSERT_GE(result.steps.size(), 3u);
  EXPECT_EQ(result.steps[0].order, 2);
  EXPECT_NE(result.steps[1].action.find("added a pair"), std::string::npos);
}

TEST(OrderSelection, PrunesNegligiblePolesFromTooHighAnOrder) {
  OrderSelectionOptions options;
  options.target_relative_rms_error = kTarget;
  options.initial_order = 10;
  options.fit.asymptote = Asymptote::kDE;
  const OrderSelectionResult result = selectOrder(t1Data(), options);
  EXPECT_EQ(result.order, 6) << result.fullReport();
  EXPECT_TRUE(result.target_reached);
  bool removed = false;
  for (const OrderSelectionStep& s : result.steps) {
    if (s.action.find("removed") != std::string::npos) removed = true;
  }
  EXPECT_TRUE(removed) << result.fullReport();
}

TEST(OrderSelection, UnreachableTargetSaysSo) {
  OrderSelectionOptions options;
  options.target_relative_rms_error = 1e-10;
  options.initial_order = 2;
  options.max_order = 4;
  options.fit.asymptote = Asymptote::kDE;
  const OrderSelectionResult result = selectOrder(t1Data(), options);
  EXPECT_FALSE(result.target_reached);
  EXPECT_LE(result.order, 4);
  EXPECT_EQ(result.fit.summary.status, VectorFitStatus::kToleranceNotReached);
  EXPECT_NE(result.reason.find("not reached up to order 4"), std::string::npos) << result.reason;
  EXPECT_NE(result.briefReport().find("NOT reached"), std::string::npos);
}

TEST(OrderSelection, GivenInitialPolesStartTheSearch) {
  // Started from the converged poles of a first search, a second search needs no growth:
  // one fit, from exactly the given poles, at the true order.
  OrderSelectionOptions options;
  options.target_relative_rms_error = kTarget;
  options.initial_order = 2;
  options.prune = false;
  options.fit.asymptote = Asymptote::kDE;
  const OrderSelectionResult first = selectOrder(t1Data(), options);
  ASSERT_TRUE(first.target_reached) << first.fullReport();
  options.fit.initial_poles = first.fit.model.poles;
  options.initial_order = static_cast<int>(first.fit.model.poles.size());
  const OrderSelectionResult second = selectOrder(t1Data(), options);
  ASSERT_EQ(second.steps.size(), 1u) << second.fullReport();
  EXPECT_EQ(second.steps[0].action, "given initial poles");
  EXPECT_TRUE(second.target_reached);
  EXPECT_EQ(second.order, first.order);
  // A count that does not match initial_order is refused, naming both.
  options.initial_order = 2;
  try {
    (void)selectOrder(t1Data(), options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fit.initial_poles: expected initial_order = 2 poles"),
              std::string::npos)
        << e.what();
  }
}

/// T1 with every pole's frequency moved by `factor` (residues, D and E kept): a "sample" of
/// the nominal T1, as a dispersion draws it.
testcases::KnownResponse movedT1(double factor) {
  testcases::KnownResponse r = testcases::caseT1();
  for (Complex& a : r.poles) a *= factor;
  return r;
}

/// The search of the POGO fast method (one relocation per growth fit, no pruning).
OrderSelectionOptions warmSearchOptions() {
  OrderSelectionOptions options;
  options.target_relative_rms_error = kTarget;
  options.initial_order = 2;
  options.prune = false;
  options.growth_iterations = 1;
  options.fit.asymptote = Asymptote::kDE;
  return options;
}

/// The largest relative distance from a fitted pole to the nearest closed-form pole.
double worstPoleDistance(const VectorXcd& fitted, const std::vector<Complex>& exact) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < fitted.size(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < exact.size(); ++j) {
      const Complex b = exact[j];
      nearest = std::min(nearest, std::abs(fitted[i] - b) / std::abs(b));
    }
    worst = std::max(worst, nearest);
  }
  return worst;
}

/// ||model - data|| / ||data|| over the samples of `data`.
double relativeMisfit(const RationalModel& model, const FrequencyResponse& data) {
  const MatrixXcd fitted = evaluateAtSamples(model, data.s);
  return (fitted - data.samples).norm() / data.samples.norm();
}

TEST(OrderSelection, GivenPolesOfANearbyResponseNeedOneRelocation) {
  // The nominal's converged poles start the fit of a sample whose poles moved by 0.5 %: with
  // given_poles_iterations = 1 one relocation meets the target and is the fit (not continued);
  // its poles are the sample's closed-form poles and its error, measured against the closed
  // form between the samples, is within the target's order.
  constexpr double kMove = 1.005;
  const FrequencyResponse sample_data = movedT1(kMove).sample(testcases::linearHz(1.0, 500.0, 200));
  OrderSelectionOptions options = warmSearchOptions();
  const OrderSelectionResult nominal = selectOrder(t1Data(), options);
  ASSERT_TRUE(nominal.target_reached) << nominal.fullReport();
  options.fit.initial_poles = nominal.fit.model.poles;
  options.initial_order = static_cast<int>(nominal.fit.model.poles.size());
  // Without the option the capped first fit is continued to convergence: two fits.
  const OrderSelectionResult continued = selectOrder(sample_data, options);
  ASSERT_TRUE(continued.target_reached) << continued.fullReport();
  EXPECT_EQ(continued.steps.size(), 2u) << continued.fullReport();

  options.given_poles_iterations = 1;
  const OrderSelectionResult warm = selectOrder(sample_data, options);
  ASSERT_EQ(warm.steps.size(), 1u) << warm.fullReport();
  EXPECT_EQ(warm.steps[0].action, "given initial poles");
  EXPECT_EQ(warm.steps[0].iterations, 1);
  // Their residues alone tried first (given_poles_residues_first): they miss (the poles
  // moved), then the same one relocation.
  OrderSelectionOptions residues_first = options;
  residues_first.given_poles_residues_first = true;
  const OrderSelectionResult tried = selectOrder(sample_data, residues_first);
  ASSERT_EQ(tried.steps.size(), 2u) << tried.fullReport();
  EXPECT_EQ(tried.steps[0].action, "given initial poles (residues only)");
  EXPECT_GT(tried.steps[0].measured_error, kTarget);
  EXPECT_EQ(tried.steps[1].action, "given initial poles");
  EXPECT_EQ(tried.fit.model.poles, warm.fit.model.poles);
  EXPECT_TRUE(warm.target_reached);
  EXPECT_EQ(warm.order, nominal.order);
  EXPECT_EQ(warm.fit.summary.status, VectorFitStatus::kConverged) << warm.fit.summary.message;
  EXPECT_LE(warm.fit.summary.relative_rms_error, kTarget);
  // A fit of exact rational data at its true order that meets 1e-10 has its poles to ~1e-9.
  constexpr double kPoleTolerance = 1e-7;
  EXPECT_LT(worstPoleDistance(warm.fit.model.poles, movedT1(kMove).poles), kPoleTolerance);
  const testcases::KnownResponse exact = movedT1(kMove);
  const FrequencyResponse between = exact.sample(testcases::linearHz(2.25, 498.75, 199));
  constexpr double kOffGridFactor = 10.0;  // off the fitted samples, within this of the target
  EXPECT_LT(relativeMisfit(warm.fit.model, between), kOffGridFactor * kTarget);
}

TEST(OrderSelection, GivenPolesThatStillFitNeedNoRelocation) {
  // The nominal's converged poles start the fit of the same response (a sweep's time whose R
  // did not move), their residues tried first (given_poles_residues_first): they meet the
  // target, no relocation (0 iterations, one step), and the fit is the closed form's.
  OrderSelectionOptions options = warmSearchOptions();
  const OrderSelectionResult nominal = selectOrder(t1Data(), options);
  ASSERT_TRUE(nominal.target_reached) << nominal.fullReport();
  options.fit.initial_poles = nominal.fit.model.poles;
  options.initial_order = static_cast<int>(nominal.fit.model.poles.size());
  options.given_poles_iterations = 1;
  options.given_poles_residues_first = true;
  const OrderSelectionResult warm = selectOrder(t1Data(), options);
  ASSERT_EQ(warm.steps.size(), 1u) << warm.fullReport();
  EXPECT_EQ(warm.steps[0].action, "given initial poles (residues only)");
  EXPECT_EQ(warm.steps[0].iterations, 0);
  EXPECT_TRUE(warm.target_reached);
  EXPECT_LE(warm.fit.summary.relative_rms_error, kTarget);
  constexpr double kPoleTolerance = 1e-7;
  EXPECT_LT(worstPoleDistance(warm.fit.model.poles, testcases::caseT1().poles), kPoleTolerance);
}

TEST(OrderSelection, GivenPolesThatMissAfterTheirRelocationFallBackToTheSearch) {
  // Given poles one pair short of the response (T1 without its 250 Hz pair, moved by 0.5 %)
  // cannot meet the target at their order: the search grows from their relocation as it would
  // have, to T1's true order, and that fit is continued to convergence.
  const testcases::KnownResponse exact = movedT1(1.005);
  std::vector<Complex> short_of_a_pair;
  for (const Complex& a : testcases::caseT1().poles)
    if (std::abs(a.imag()) < kTwoPi * 200.0) short_of_a_pair.push_back(a);
  ASSERT_EQ(short_of_a_pair.size(), 4u);
  OrderSelectionOptions options = warmSearchOptions();
  options.fit.initial_poles = Eigen::Map<const VectorXcd>(short_of_a_pair.data(), 4);
  options.initial_order = 4;
  options.given_poles_iterations = 1;
  const OrderSelectionResult r =
      selectOrder(exact.sample(testcases::linearHz(1.0, 500.0, 200)), options);
  ASSERT_GE(r.steps.size(), 3u) << r.fullReport();
  EXPECT_EQ(r.steps[0].action, "given initial poles");
  EXPECT_GT(r.steps[0].measured_error, kTarget) << r.fullReport();
  EXPECT_NE(r.steps[1].action.find("added a pair"), std::string::npos) << r.fullReport();
  EXPECT_EQ(r.steps.back().action, "continued to convergence") << r.fullReport();
  EXPECT_TRUE(r.target_reached) << r.fullReport();
  EXPECT_EQ(r.order, 6);
  EXPECT_LE(r.fit.summary.relative_rms_error, kTarget);
  EXPECT_EQ(r.fit.summary.status, VectorFitStatus::kConverged) << r.fit.summary.message;
}

TEST(OrderSelection, CappedGrowthFitsReachTheSameOrderInFewerIterations) {
  OrderSelectionOptions options;
  options.target_relative_rms_error = kTarget;
  options.initial_order = 2;
  options.prune = false;
  options.fit.asymptote = Asymptote::kDE;
  const OrderSelectionResult full = selectOrder(t1Data(), options);
  options.growth_iterations = 1;
  const OrderSelectionResult capped = selectOrder(t1Data(), options);
  ASSERT_TRUE(full.target_reached) << full.fullReport();
  ASSERT_TRUE(capped.target_reached) << capped.fullReport();
  EXPECT_EQ(capped.order, full.order) << capped.fullReport();
  EXPECT_LT(capped.fit.summary.relative_rms_error, kTarget);
  const auto total = [](const OrderSelectionResult& r) {
    int n = 0;
    for (const OrderSelectionStep& s : r.steps) n += s.iterations;
    return n;
  };
  EXPECT_LT(total(capped), total(full)) << capped.fullReport() << full.fullReport();
  // Every growth fit but the finishing one stopped at the cap.
  for (std::size_t i = 0; i + 1 < capped.steps.size(); ++i)
    EXPECT_LE(capped.steps[i].iterations, 1);
  options.growth_iterations = -1;
  EXPECT_THROW((void)selectOrder(t1Data(), options), InputError);
  options.growth_iterations = 1;
  options.given_poles_iterations = -1;
  try {
    (void)selectOrder(t1Data(), options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("given_poles_iterations: expected >= 0"),
              std::string::npos)
        << e.what();
  }
}

TEST(OrderSelection, OptionsAreValidated) {
  const FrequencyResponse data = t1Data();
  OrderSelectionOptions options;
  options.target_relative_rms_error = 0.0;
  EXPECT_THROW((void)selectOrder(data, options), InputError);
  options.target_relative_rms_error = 1e-3;
  options.max_order = 1;
  try {
    (void)selectOrder(data, options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("OrderSelectionOptions.max_order: expected >= "
                                         "initial_order (2), found 1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace lvstab::fit

namespace lvstab::fit {
namespace {

/// Entry 2 is 1e8 times smaller than entry 1 and has one more pair (200 Hz).
FrequencyResponse unequalEntries() {
  testcases::KnownResponse r;
  r.rows = 1;
  r.cols = 2;
  const double small = 1e-8;
  r.add(kTwoPi * Complex(-1.0, 20.0),
        {kTwoPi * Complex(1.0, 0.5), small * kTwoPi * Complex(2.0, -1.0)});
  r.add(kTwoPi * Complex(-3.0, 80.0),
        {kTwoPi * Complex(-2.0, 1.0), small * kTwoPi * Complex(1.0, 1.0)});
  r.add(kTwoPi * Complex(-6.0, 200.0), {Complex(0.0, 0.0), small * kTwoPi * Complex(5.0, 2.0)});
  r.d = {1.0, small};
  r.e = {0.0, 0.0};
  return r.sample(testcases::linearHz(1.0, 300.0, 300));
}

TEST(OrderSelection, WorstEntryMeasureFitsTheSmallEntryToo) {
  const FrequencyResponse data = unequalEntries();
  OrderSelectionOptions options;
  options.target_relative_rms_error = 1e-6;
  const OrderSelectionResult overall = selectOrder(data, options);
  EXPECT_TRUE(overall.target_reached) << overall.fullReport();
  EXPECT_EQ(overall.order, 4) << overall.fullReport();
  EXPECT_GT(overall.fit.summary.entry_relative_rms_error[1], 1e-3);  // entry 2 is poor
  options.measure = ErrorMeasure::kWorstEntryRelativeRms;
  const OrderSelectionResult worst = selectOrder(data, options);
  EXPECT_TRUE(worst.target_reached) << worst.fullReport();
  EXPECT_EQ(worst.order, 6) << worst.fullReport();
  EXPECT_LT(worst.fit.summary.entry_relative_rms_error.maxCoeff(), 1e-6);
  EXPECT_NE(worst.reason.find("worst-entry"), std::string::npos) << worst.reason;
}

TEST(OrderSelection, VectorFitTargetOnTheWorstEntry) {
  // Order 4 misses the 200 Hz pair that only the small entry has: the overall error meets
  // 1e-6, the worst entry's does not, and the fit's status follows the measure asked for.
  const FrequencyResponse data = unequalEntries();
  VectorFitOptions options;
  options.order = 4;
  options.target_relative_rms_error = 1e-6;
  const VectorFitResult overall = vectorFit(data, options);
  EXPECT_EQ(overall.summary.status, VectorFitStatus::kConverged) << overall.summary.fullReport();
  options.target_measure = ErrorMeasure::kWorstEntryRelativeRms;
  const VectorFitResult worst = vectorFit(data, options);
  EXPECT_EQ(worst.summary.status, VectorFitStatus::kToleranceNotReached)
      << worst.summary.fullReport();
  EXPECT_NE(worst.summary.message.find("worst entry's relative RMS error"), std::string::npos)
      << worst.summary.message;
  // At order 6 both entries are exact: the early stop (two pole sets below the target)
  // ends the iteration on the worst entry's error.
  options.order = 6;
  const VectorFitResult six = vectorFit(data, options);
  EXPECT_EQ(six.summary.status, VectorFitStatus::kConverged) << six.summary.fullReport();
  EXPECT_LT(six.summary.entry_relative_rms_error.maxCoeff(), 1e-6);
  EXPECT_NE(six.summary.message.find("worst entry's relative RMS error"), std::string::npos)
      << six.summary.message;
}

}  // namespace
}  // namespace lvstab::fit

namespace lvstab::fit {
namespace {

/// 10 pairs (damping 3 %) spread logarithmically over 1.5 Hz - 8 kHz, 2 entries, 600
/// logarithmic samples 1 Hz - 10 kHz: the true order is 20.
FrequencyResponse twentyPoles() {
  testcases::KnownResponse r;
  r.rows = 1;
  r.cols = 2;
  constexpr int kPairs = 10;
  for (int p = 0; p < kPairs; ++p) {
    const double f_hz = 1.5 * std::pow(8000.0 / 1.5, static_cast<double>(p) / (kPairs - 1));
    const Complex a = kTwoPi * f_hz * Complex(-0.03, 1.0);
    const double scale = 0.03 * std::abs(a);
    r.add(a, {scale * Complex(1.0, 0.3 * p - 1.0), scale * Complex(0.5 - 0.1 * p, 1.0)});
  }
  r.d = {0.2, 0.25};
  r.e = {0.0, 0.0};
  constexpr Eigen::Index kSamples = 600;
  VectorXd f(kSamples);
  for (Eigen::Index k = 0; k < kSamples; ++k)
    f[k] = std::pow(1e4, static_cast<double>(k) / (kSamples - 1));
  return r.sample(f);
}

TEST(OrderSelection, ManyPolesAreFoundInAFewStepsAtTheTrueOrder) {
  OrderSelectionOptions options;
  options.target_relative_rms_error = 1e-6;
  const OrderSelectionResult result = selectOrder(twentyPoles(), options);
  EXPECT_TRUE(result.target_reached) << result.fullReport();
  EXPECT_EQ(result.order, 20) << result.fullReport();
  // One pair per step would need 9 growth fits plus the pruning; several pairs per step,
  // the negligible poles dropped at once and residues-only trials need far fewer.
  constexpr std::size_t kMaxSteps = 8;
  EXPECT_LE(result.steps.size(), kMaxSteps) << result.fullReport();
  EXPECT_FALSE(result.noise_floor);
}

}  // namespace
}  // namespace lvstab::fit

namespace lvstab::fit {
namespace {

// Issue 17: six true poles plus 1e-3 noise. The error stops improving at the true order, 6;
// asked for 1e-6 the search must stop within 2 orders of where it stopped improving (no fit
// above order 8) and say "noise floor".
TEST(OrderSelection, NoisyDataStopWithinTwoOrdersOfTheNoiseFloor) {
  OrderSelectionOptions options;
  options.target_relative_rms_error = 1e-6;
  options.fit.asymptote = Asymptote::kD;
  const OrderSelectionResult result = selectOrder(testcases::noisySixPoles(), options);
  constexpr int kTrueOrder = 6;
  constexpr int kOrdersPastTheFloor = 2;
  EXPECT_TRUE(result.noise_floor) << result.fullReport();
  EXPECT_FALSE(result.target_reached);
  EXPECT_LE(std::abs(result.noise_floor_order - kTrueOrder), kOrdersPastTheFloor)
      << result.fullReport();
  int highest = 0;
  for (const OrderSelectionStep& s : result.steps) highest = std::max(highest, s.order);
  EXPECT_LE(highest, result.noise_floor_order + kOrdersPastTheFloor) << result.fullReport();
  EXPECT_NE(result.reason.find("noise floor"), std::string::npos) << result.reason;
}

}  // namespace
}  // namespace lvstab::fit
