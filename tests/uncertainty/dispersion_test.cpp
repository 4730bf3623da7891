#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include <boost/math/distributions/normal.hpp>

#include "lvstab/core/error.h"
#include "lvstab/model/pogo_analysis.h"
#include "lvstab/pogo/margins.h"
#include "lvstab/report/dispersion_json.h"
#include "lvstab/uncertainty/dispersion.h"
#include "pogo/exact_internal.h"
#include "test_support.h"

namespace lvstab::uncertainty {
namespace {

constexpr const char* kDampingPath = "structure.damping.modal";

std::vector<pogo::Root> bandRoots(const pogo::PogoResult& r) {
  std::vector<pogo::Root> out;
  for (const pogo::Root& root : r.roots) {
    if (root.kind == pogo::RootKind::kBand) out.push_back(root);
  }
  return out;
}

TEST(ClopperPearson, MatchesTheBinomialTailsAtItsEnds) {
  // At the bounds the binomial tails equal alpha / 2 (the defining property), summed here.
  const long n = 50, k = 7;
  const Interval ci = clopperPearson(k, n);
  const auto tail = [&](double p, long from, long to) {
    double sum = 0.0;
    for (long j = from; j <= to; ++j) {
      sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(j + 1.0) - std::lgamma(n - j + 1.0) +
                      j * std::log(p) + (n - j) * std::log1p(-p));
    }
    return sum;
  };
  EXPECT_NEAR(tail(ci.lower, k, n), 0.025, 1e-10);
  EXPECT_NEAR(tail(ci.upper, 0, k), 0.025, 1e-10);
  EXPECT_EQ(clopperPearson(0, 10).lower, 0.0);
  EXPECT_NEAR(clopperPearson(0, 10).upper, 1.0 - std::pow(0.025, 0.1), 1e-12);  // closed form
  EXPECT_THROW((void)clopperPearson(3, 2), InputError);
}

TEST(Percentile, LinearInterpolationIgnoresNaN) {
  EXPECT_DOUBLE_EQ(percentile({3.0, 1.0, NAN, 2.0, 4.0}, 50.0), 2.5);
  EXPECT_DOUBLE_EQ(percentile({1.0, 2.0}, 100.0), 2.0);
}

TEST(Distribution, QuantilesMatchClosedForms) {
  DispersionEntry normal{"x", Distribution::kNormal, 2.0, 0.5, {}, {}};
  EXPECT_NEAR(normal.quantile(0.975), 2.0 + 0.5 * 1.959963984540054, 1e-12);
  DispersionEntry uniform{"x", Distribution::kUniform, 1.0, 3.0, {}, {}};
  EXPECT_DOUBLE_EQ(uniform.quantile(0.25), 1.5);
  DispersionEntry logn{"x", Distribution::kLognormal, 2.0, 0.3, {}, {}};
  EXPECT_NEAR(logn.quantile(0.5), 2.0, 1e-14);
  DispersionEntry trunc{"x", Distribution::kTruncatedNormal, 0.0, 1.0, -1.0, 1.0};
  EXPECT_NEAR(trunc.quantile(0.5), 0.0, 1e-14);  // symmetric truncation keeps the median
  EXPECT_GE(trunc.quantile(1e-12), -1.0);
  EXPECT_LE(trunc.quantile(1.0 - 1e-12), 1.0);
}

TEST(Dispersion, BadEntriesNameTheFieldPath) {
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  try {
    (void)parseDispersions("- {path: structure.damping.modal, distribution: gamma}", "d.yaml", doc);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dispersions[0].distribution"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos);
  }
  EXPECT_THROW((void)parseDispersions("- {path: structure.nope, distribution: normal, "
                                      "parameters: {mean: 1, std: 1}}",
                                      "d.yaml", doc),
               InputError);
}

/// Sample 13 of seed 1 of examples/stage1_60s_dispersions.yaml (a low cavitation compliance):
/// its 1 Hz feed root (-2.16 + 6.14j) and the 1 Hz pole of R (-2.17 + 6.36j) lie on either side
/// of the band region's lower edge (2 pi rad/s), 0.14 and 0.08 rad/s from it.
model::Vehicle lowCavitationSample(const ModelDocument& doc) {
  return doc.vehicleWith({{kDampingPath, 0.021177265906845273},
                          {"propulsion.feedline[4].gain", 1.150905525582312},
                          {"propulsion.feedline[4].cavitation_compliance", 6.171506713348513e-09},
                          {"propulsion.feedline[3].compliance", 3.5339826403042405e-08}});
}

TEST(Dispersion, ARootAndAPoleOnEitherSideOfTheRegionsEdgeAreCounted) {
  // The count used to lose the pair's 2 pi turn between two contour nodes 47 rad/s apart
  // ("count mismatch: 7 counted, 6 found"). Reference: the winding of the same region tracked
  // from 16384 uniform nodes per edge (0.046 rad/s apart on the lower edge), which resolve the
  // pair without knowing where it is.
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const model::Vehicle v = lowCavitationSample(doc);
  const pogo::PogoResult r = samplePogo(v);
  ASSERT_TRUE(r.exact);
  const pogo::Completeness& c = r.exact->completeness;
  EXPECT_EQ(r.status, pogo::PogoStatus::kOk) << r.message;
  EXPECT_EQ(c.count, c.found);
  const pogo::CoupledProblem problem = pogo::coupledProblem(v);
  const double omega_ref = pogo::resolveOptions(v).band.omegaMax();
  constexpr int kDenseNodesPerEdge = 16384;
  const pogo::Winding dense =
      pogo::windingNumber(problem, c.region_re_min, c.region_re_max, c.region_im_min,
                          c.region_im_max, omega_ref, kDenseNodesPerEdge, 10 * kDenseNodesPerEdge);
  ASSERT_TRUE(dense.ok);
  EXPECT_EQ(c.winding, dense.winding);
  EXPECT_EQ(static_cast<int>(bandRoots(r).size()), c.found);
}

TEST(Dispersion, WarmStartedSamplesHaveTheRootsOfColdAnalyses) {
  // The warm start (the nominal fit's poles, the nominal roots as extra starts) changes where
  // the fit and Newton start, not the roots: each band root of a cold analysis of the same
  // sample to the Newton tolerance (1e-12 |s|, here 1e-9 |s| with the fit's differences).
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const DispersionSpec spec = parseDispersions(
      "- {path: structure.damping.modal, distribution: lognormal, parameters: {median: 0.02, "
      "log_std: 0.3}}\n- {path: \"propulsion.feedline[4].cavitation_compliance\", distribution: "
      "lognormal, parameters: {median: 1.0e-8, log_std: 0.4}}\n",
      "d.yaml", doc);
  DispersionOptions options;
  options.samples = 8;
  options.seed = 11;
  const Sampler sampler(spec, options);
  const NominalAnalysis nominal = nominalAnalysis(doc, options);
  ASSERT_GT(nominal.warm_start.fit_poles.size(), 0);
  ASSERT_FALSE(nominal.warm_start.roots.empty());
  constexpr double kRootShare = 1e-9;
  for (long i = 0; i < options.samples; ++i) {
    const std::vector<double> x = sampler.values(i);
    const model::Vehicle v =
        doc.vehicleWith({{spec.entries[0].path, x[0]}, {spec.entries[1].path, x[1]}});
    const pogo::PogoResult warm = samplePogo(v, nominal.warm_start);
    const pogo::PogoResult cold = samplePogo(v);
    ASSERT_EQ(cold.status, pogo::PogoStatus::kOk) << cold.message;
    const std::vector<pogo::Root> a = bandRoots(warm), b = bandRoots(cold);
    ASSERT_EQ(a.size(), b.size()) << "sample " << i;
    for (const pogo::Root& root : b) {
      double nearest = INFINITY;
      for (const pogo::Root& other : a) nearest = std::min(nearest, std::abs(other.s - root.s));
      EXPECT_LE(nearest, kRootShare * std::abs(root.s)) << "sample " << i;
    }
  }
}

/// The margins of two samples bit for bit (NaN equal to NaN) and their outcomes.
bool sameMargins(const SampleResult& a, const SampleResult& b) {
  if (a.margins.size() != b.margins.size()) return false;
  for (std::size_t k = 0; k < a.margins.size(); ++k) {
    for (std::size_t m = 0; m < kMarginKinds; ++m) {
      if (std::bit_cast<std::uint64_t>(a.margins[k][m].value) !=
              std::bit_cast<std::uint64_t>(b.margins[k][m].value) ||
          a.margins[k][m].outcome != b.margins[k][m].outcome)
        return false;
    }
  }
  return true;
}

class TwoProcessShares : public ::testing::TestWithParam<pogo::MarginScope> {};

TEST_P(TwoProcessShares, GatherToTheSamplesOfOneProcess) {
  // runDispersion split over two "ranks" of one process (the gather concatenates the blocks as
  // MPI_Gatherv does): every sample and the summary bit-identical to one process (with and
  // without the band roots' margins).
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const DispersionSpec spec = parseDispersions(
      "- {path: structure.damping.modal, distribution: lognormal, parameters: {median: 0.02, "
      "log_std: 0.3}}\n- {path: \"propulsion.feedline[4].gain\", distribution: uniform, "
      "parameters: {min: 1.0, max: 1.2}}\n",
      "d.yaml", doc);
  DispersionOptions options;
  options.samples = 5;
  options.seed = 5;
  options.threads = 1;
  options.margins = GetParam();
  const DispersionRun one = runDispersion(doc, spec, options);
  std::vector<double> second_block;
  ProcessShare rank1{
      1, 2,
      [&](const std::vector<double>& local, const std::vector<int>&, const std::vector<int>&) {
        second_block = local;
        return std::vector<double>{};
      }};
  const DispersionRun r1 = runDispersion(doc, spec, options, rank1);
  EXPECT_FALSE(r1.root_process);
  EXPECT_TRUE(r1.samples.empty());
  ProcessShare rank0{0, 2,
                     [&](const std::vector<double>& local, const std::vector<int>& counts,
                         const std::vector<int>& offsets) {
                       EXPECT_EQ(offsets[1], static_cast<int>(local.size()));
                       EXPECT_EQ(counts[1], static_cast<int>(second_block.size()));
                       std::vector<double> all = local;
                       all.insert(all.end(), second_block.begin(), second_block.end());
                       return all;
                     }};
  const DispersionRun two = runDispersion(doc, spec, options, rank0);
  ASSERT_EQ(two.samples.size(), one.samples.size());
  for (std::size_t i = 0; i < one.samples.size(); ++i) {
    EXPECT_EQ(two.samples[i].index, one.samples[i].index);
    EXPECT_EQ(two.samples[i].values, one.samples[i].values);
    EXPECT_EQ(two.samples[i].damping_ratio, one.samples[i].damping_ratio);
    EXPECT_EQ(two.samples[i].frequency_hz, one.samples[i].frequency_hz);
    EXPECT_EQ(two.samples[i].growing, one.samples[i].growing);
    EXPECT_TRUE(sameMargins(two.samples[i], one.samples[i])) << "sample " << i;
    EXPECT_EQ(one.samples[i].margins.size(),
              GetParam() == pogo::MarginScope::kBand ? one.nominal.band_roots.size() : 0U);
  }
  EXPECT_EQ(two.summary.growing, one.summary.growing);
  EXPECT_EQ(two.summary.failed, one.summary.failed);
  for (std::size_t k = 0; k < one.summary.roots.size(); ++k)
    EXPECT_EQ(two.summary.roots[k].damping_percentiles, one.summary.roots[k].damping_percentiles);
  ProcessShare no_gather{0, 2, {}};
  EXPECT_THROW((void)runDispersion(doc, spec, options, no_gather), InputError);
}

INSTANTIATE_TEST_SUITE_P(Dispersion, TwoProcessShares,
                         ::testing::Values(pogo::MarginScope::kNone, pogo::MarginScope::kBand));

TEST(Dispersion, MarginsOfEveryRootIsRefused) {
  DispersionOptions options;
  options.margins = pogo::MarginScope::kAll;
  EXPECT_THROW(options.validate(), InputError);
}

TEST(Dispersion, GrowingCountsEveryGrowingRootAndBandGrowingTheBandOnly) {
  // The seed's fixed-duct equations (kinematics: seed) give stage1_60s a real root at
  // +0.098 rad/s (outside the band) while its band roots stay damped: every sample grows
  // (the verdict of lvstab pogo), none in the band.
  std::ifstream in(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string key = "propulsion:\n";
  yaml.insert(yaml.find(key) + key.size(), "  kinematics: seed\n");
  const ModelDocument doc = ModelDocument::fromText(yaml, "seed.yaml");
  const DispersionSpec spec = parseDispersions(
      "- {path: structure.damping.modal, distribution: uniform, parameters: {min: 0.018, max: "
      "0.022}}\n",
      "d.yaml", doc);
  DispersionOptions options;
  options.samples = 4;
  options.threads = 1;
  const DispersionRun run = runDispersion(doc, spec, options);
  for (const SampleResult& r : run.samples) {
    ASSERT_EQ(r.status, SampleStatus::kOk) << r.message;
    EXPECT_TRUE(r.growing);
    EXPECT_FALSE(r.band_growing);
  }
  EXPECT_EQ(run.summary.growing, options.samples);
  EXPECT_EQ(run.summary.band_growing, 0);
  const nlohmann::json j = report::dispersionJson(run.summary);
  EXPECT_EQ(j["growing"], options.samples);
  EXPECT_EQ(j["band_growing"], 0);
}

TEST(Dispersion, SamplesDoNotDependOnTheThreadCount) {
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s.yaml"));
  const DispersionSpec spec = parseDispersions(
      "- {path: structure.damping.modal, distribution: lognormal, parameters: {median: 0.02, "
      "log_std: 0.3}}\n- {path: \"propulsion.feedline[4].gain\", distribution: uniform, "
      "parameters: {min: 1.0, max: 1.2}}\n",
      "d.yaml", doc);
  DispersionOptions options;
  options.samples = 12;
  options.seed = 7;
  options.latin_hypercube = true;
  const Sampler sampler(spec, options);
  const NominalAnalysis nominal_analysis = nominalAnalysis(doc, options);
  const std::vector<pogo::Root>& nominal = nominal_analysis.band_roots;
  const std::vector<SampleResult> one = runSamples(doc, sampler, nominal_analysis, 0, 12, 1);
  const std::vector<SampleResult> two = runSamples(doc, sampler, nominal_analysis, 0, 12, 2);
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].values, two[i].values);
    for (std::size_t k = 0; k < nominal.size(); ++k) {
      EXPECT_EQ(std::bit_cast<std::uint64_t>(one[i].damping_ratio[k]),
                std::bit_cast<std::uint64_t>(two[i].damping_ratio[k]));
    }
  }
  // Latin hypercube: one sample in each of the 12 strata of the gain.
  std::vector<int> strata(12, 0);
  for (const SampleResult& r : one)
    ++strata[static_cast<std::size_t>((r.values[1] - 1.0) / 0.2 * 12.0)];
  for (int c : strata) EXPECT_EQ(c, 1);
}

TEST(Dispersion, StructuralDampingOfTheUnstableExampleHasTheNormalCdfAtItsNeutralValue) {
  const ModelDocument doc =
      ModelDocument::load(lvstab::testing::sourcePath("examples/stage1_60s_unstable.yaml"));
  const model::Vehicle v = doc.vehicleWith({});
  const pogo::PogoResult nominal = pogo::analyze(v).result;
  const pogo::CoupledProblem problem = pogo::coupledProblem(v);
  const double omega_ref = pogo::resolveOptions(v).band.omegaMax();
  // Growing iff the damping is below the largest neutral value over the oscillatory roots
  // found (a growing root outside the band makes the vehicle unstable too).
  double factor = 0.0;
  for (const pogo::Root& root : nominal.roots) {
    if (root.kind != pogo::RootKind::kBand && root.kind != pogo::RootKind::kOutsideBand) continue;
    const pogo::Margin m =
        pogo::rootMargin(problem, root.s, omega_ref, pogo::MarginParameter::kDamping);
    if (m.found) factor = std::max(factor, m.value);
  }
  ASSERT_GT(factor, 1.0);  // the example is unstable: more damping is needed
  const double zeta0 = doc.value(kDampingPath);
  const double neutral = factor * zeta0;
  const double mean = 1.1 * neutral, std_dev = 0.1 * neutral;
  const DispersionSpec spec = parseDispersions(
      fmt::format("- {{path: {}, distribution: normal, parameters: {{mean: {}, std: {}}}}}",
                  kDampingPath, mean, std_dev),
      "d.yaml", doc);
  DispersionOptions options;
  options.samples = 240;
  options.seed = 2026;
  const Sampler sampler(spec, options);
  const std::vector<SampleResult> rs =
      runSamples(doc, sampler, nominalAnalysis(doc, options), 0, options.samples, 2);
  long growing = 0;
  for (const SampleResult& r : rs) {
    ASSERT_EQ(r.status, SampleStatus::kOk) << r.message;
    growing += r.growing ? 1 : 0;
  }
  const Interval ci = clopperPearson(growing, options.samples);
  const double expected =
      boost::math::cdf(boost::math::normal_distribution<double>(mean, std_dev), neutral);
  EXPECT_LE(ci.lower, expected);
  EXPECT_GE(ci.upper, expected);
}

}  // namespace
}  // namespace lvstab::uncertainty
