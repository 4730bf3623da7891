// lvstab fit benchmarks: relaxed vector fitting to convergence.
//
//   ./build/lvstab_bench --benchmark_filter=VectorFit
//
// BM_VectorFitPogoSize is the issue 4 target: 8 entries x 400 samples x 6 poles, the
// full fit to convergence, under 1 ms on one core. The others show the scaling in the
// samples, the entries and the order.
#include <cmath>
#include <ctime>
#include <random>

#include <benchmark/benchmark.h>

#include "lvstab/core/numeric.h"
#include "lvstab/fit/order_selection.h"
#include "lvstab/fit/vector_fit.h"

namespace {

using lvstab::Complex;
using lvstab::kTwoPi;
using lvstab::MatrixXcd;
using lvstab::VectorXd;
namespace fit = lvstab::fit;

/// A response with `order` poles (pairs, plus a real pole for an odd order) spread over
/// 5 ... 400 Hz (the pairs' times pole_factor), `entries` columns of random residues and D,
/// sampled at `samples` frequencies from 1 to 500 Hz.
fit::FrequencyResponse syntheticResponse(int samples, int entries, int order,
                                         double pole_factor = 1.0) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Complex> poles;
  if (order % 2 == 1) poles.push_back(Complex(-kTwoPi * 30.0, 0.0));
  const int pairs = order / 2;
  for (int p = 0; p < pairs; ++p) {
    const double f = 5.0 * std::pow(80.0, pairs == 1 ? 0.5 : static_cast<double>(p) / (pairs - 1));
    const Complex a = pole_factor * kTwoPi * f * Complex(-0.03, 1.0);
    poles.push_back(a);
    poles.push_back(std::conj(a));
  }
  MatrixXcd residues(static_cast<Eigen::Index>(poles.size()), entries);
  for (Eigen::Index n = 0; n < residues.rows(); ++n) {
    const double scale = std::abs(poles[static_cast<std::size_t>(n)]) * 0.05;
    for (int e = 0; e < entries; ++e) {
      const bool real = poles[static_cast<std::size_t>(n)].imag() == 0.0;
      if (poles[static_cast<std::size_t>(n)].imag() < 0.0) {
        residues(n, e) = std::conj(residues(n - 1, e));
      } else {
        residues(n, e) = scale * Complex(u(rng), real ? 0.0 : u(rng));
      }
    }
  }
  const VectorXd f = VectorXd::LinSpaced(samples, 1.0, 500.0);
  MatrixXcd h(samples, entries);
  for (int k = 0; k < samples; ++k) {
    const Complex s(0.0, kTwoPi * f[k]);
    for (int e = 0; e < entries; ++e) {
      Complex v(0.5 + 0.1 * e, 0.0);
      for (Eigen::Index n = 0; n < residues.rows(); ++n) {
        v += residues(n, e) / (s - poles[static_cast<std::size_t>(n)]);
      }
      h(k, e) = v;
    }
  }
  return fit::FrequencyResponse::fromHz(f, h, 1, entries);
}

void runFit(benchmark::State& state, int samples, int entries, int order) {
  const fit::FrequencyResponse data = syntheticResponse(samples, entries, order);
  fit::VectorFitOptions options;
  options.order = order;
  options.asymptote = fit::Asymptote::kD;
  int iterations = 0;
  double error = 0.0;
  for (auto _ : state) {
    const fit::VectorFitResult result = fit::vectorFit(data, options);
    benchmark::DoNotOptimize(result.model.poles.data());
    iterations = result.summary.iterations;
    error = result.summary.relative_rms_error;
    if (result.summary.status != fit::VectorFitStatus::kConverged) {
      state.SkipWithError("the fit did not converge");
      break;
    }
  }
  state.counters["iterations"] = iterations;
  state.counters["rel_rms_error"] = error;
}

void BM_VectorFitPogoSize(benchmark::State& state) { runFit(state, 400, 8, 6); }
BENCHMARK(BM_VectorFitPogoSize)->Unit(benchmark::kMicrosecond);

void BM_VectorFitSamples(benchmark::State& state) {
  runFit(state, static_cast<int>(state.range(0)), 8, 6);
}
BENCHMARK(BM_VectorFitSamples)->RangeMultiplier(2)->Range(100, 3200)->Unit(benchmark::kMicrosecond);

void BM_VectorFitEntries(benchmark::State& state) {
  runFit(state, 400, static_cast<int>(state.range(0)), 6);
}
BENCHMARK(BM_VectorFitEntries)->RangeMultiplier(2)->Range(1, 32)->Unit(benchmark::kMicrosecond);

void BM_VectorFitOrder(benchmark::State& state) {
  runFit(state, 400, 8, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_VectorFitOrder)->DenseRange(2, 12, 2)->Arg(16)->Arg(24)->Unit(benchmark::kMicrosecond);

/// A response with order / 2 pairs of damping ratio 3 % at frequencies spread logarithmically
/// over [1.5, 0.8 * fmax_hz] Hz, random residues (peaks of order 1) and D, `entries` columns,
/// sampled at `samples` logarithmically spaced frequencies from 1 Hz to fmax_hz.
fit::FrequencyResponse wideBandResponse(int samples, int entries, int order, double fmax_hz) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int pairs = order / 2;
  std::vector<Complex> poles;
  for (int p = 0; p < pairs; ++p) {
    const double t = pairs == 1 ? 0.5 : static_cast<double>(p) / (pairs - 1);
    const double f = 1.5 * std::pow(0.8 * fmax_hz / 1.5, t);
    poles.push_back(kTwoPi * f * Complex(-0.03, 1.0));
  }
  MatrixXcd residues(pairs, entries);
  for (int p = 0; p < pairs; ++p) {
    const double scale = 0.03 * std::abs(poles[static_cast<std::size_t>(p)]);
    for (int e = 0; e < entries; ++e) residues(p, e) = scale * Complex(u(rng), u(rng));
  }
  VectorXd f(samples);
  for (int k = 0; k < samples; ++k)
    f[k] = std::pow(fmax_hz, static_cast<double>(k) / (samples - 1));
  MatrixXcd h(samples, entries);
  for (int k = 0; k < samples; ++k) {
    const Complex s(0.0, kTwoPi * f[k]);
    for (int e = 0; e < entries; ++e) {
      Complex v(0.2 + 0.05 * e, 0.0);
      for (int p = 0; p < pairs; ++p) {
        const Complex a = poles[static_cast<std::size_t>(p)];
        v += residues(p, e) / (s - a) + std::conj(residues(p, e)) / (s - std::conj(a));
      }
      h(k, e) = v;
    }
  }
  return fit::FrequencyResponse::fromHz(f, h, 1, entries);
}

/// CPU time of this process (s): the build machine is shared, so wall time includes waiting.
double cpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

/// The automatic order (target `tolerance`, from order 2) against one fit at the true order,
/// both timed (CPU time) in every iteration: the counter `ratio` is search / fixed-order (the
/// issue 17 target: <= 3), `order` the order found (the true one on these exact data).
void runOrderSearch(benchmark::State& state, int samples, int entries, int order, double fmax_hz,
                    double tolerance) {
  const fit::FrequencyResponse data = wideBandResponse(samples, entries, order, fmax_hz);
  fit::VectorFitOptions fixed;
  fixed.order = order;
  fit::OrderSelectionOptions search;
  search.target_relative_rms_error = tolerance;
  double fixed_s = 0.0;
  double search_s = 0.0;
  int found = 0;
  double error = 0.0;
  for (auto _ : state) {
    double t0 = cpuSeconds();
    const fit::VectorFitResult one = fit::vectorFit(data, fixed);
    fixed_s += cpuSeconds() - t0;
    benchmark::DoNotOptimize(one.model.poles.data());
    t0 = cpuSeconds();
    const fit::OrderSelectionResult chosen = fit::selectOrder(data, search);
    search_s += cpuSeconds() - t0;
    found = chosen.order;
    error = chosen.fit.summary.relative_rms_error;
    if (!chosen.target_reached) {
      state.SkipWithError("the search did not reach the target");
      break;
    }
  }
  state.counters["fixed_ms"] = 1e3 * fixed_s / static_cast<double>(state.iterations());
  state.counters["search_ms"] = 1e3 * search_s / static_cast<double>(state.iterations());
  state.counters["ratio"] = search_s / fixed_s;
  state.counters["order"] = found;
  state.counters["rel_rms_error"] = error;
}

void BM_OrderSearch32x2000x40(benchmark::State& state) {
  runOrderSearch(state, 2000, 32, 40, 1e4, state.range(0) == 3 ? 1e-3 : 1e-6);
}
BENCHMARK(BM_OrderSearch32x2000x40)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_OrderSearch8x1000x20(benchmark::State& state) {
  runOrderSearch(state, 1000, 8, 20, 1e4, state.range(0) == 3 ? 1e-3 : 1e-6);
}
BENCHMARK(BM_OrderSearch8x1000x20)->Arg(3)->Arg(6)->Unit(benchmark::kMillisecond)->Iterations(5);

/// The fit of a dispersion sample (the POGO fast method's search and sizes: 64 samples, 8
/// entries, 22 poles, worst-entry target 1e-8, one relocation per growth fit, no pruning)
/// from the nominal's poles, the sample's poles 1 % away: the first fit continued to
/// convergence (given_poles_iterations = 0, the baseline) against kept after one relocation
/// when it meets the target (= 1), CPU time of each in the same run; `ratio` = baseline / new.
void BM_OrderSearchFromGivenPoles(benchmark::State& state) {
  constexpr int kSamples = 64;
  constexpr int kEntries = 8;
  constexpr int kOrder = 22;
  constexpr double kSampleMove = 1.01;
  fit::OrderSelectionOptions search;
  search.target_relative_rms_error = 1e-8;
  search.measure = fit::ErrorMeasure::kWorstEntryRelativeRms;
  search.prune = false;
  search.growth_iterations = 1;
  search.initial_order = kOrder;
  search.fit.asymptote = fit::Asymptote::kD;
  const fit::OrderSelectionResult nominal =
      fit::selectOrder(syntheticResponse(kSamples, kEntries, kOrder), search);
  if (!nominal.target_reached) {
    state.SkipWithError("the nominal search did not reach the target");
    return;
  }
  search.fit.initial_poles = nominal.fit.model.poles;
  search.initial_order = static_cast<int>(nominal.fit.model.poles.size());
  const fit::FrequencyResponse sample = syntheticResponse(kSamples, kEntries, kOrder, kSampleMove);
  fit::OrderSelectionOptions kept = search;
  kept.given_poles_iterations = 1;
  double continued_s = 0.0;
  double kept_s = 0.0;
  double continued_error = 0.0;
  double kept_error = 0.0;
  for (auto _ : state) {
    double t0 = cpuSeconds();
    const fit::OrderSelectionResult a = fit::selectOrder(sample, search);
    continued_s += cpuSeconds() - t0;
    t0 = cpuSeconds();
    const fit::OrderSelectionResult b = fit::selectOrder(sample, kept);
    kept_s += cpuSeconds() - t0;
    benchmark::DoNotOptimize(b.fit.model.poles.data());
    if (!a.target_reached || !b.target_reached) {
      state.SkipWithError("a sample's search did not reach the target");
      break;
    }
    continued_error = a.fit.summary.entry_relative_rms_error.maxCoeff();
    kept_error = b.fit.summary.entry_relative_rms_error.maxCoeff();
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["continued_ms"] = 1e3 * continued_s / n;
  state.counters["kept_ms"] = 1e3 * kept_s / n;
  state.counters["ratio"] = continued_s / kept_s;
  state.counters["continued_error"] = continued_error;
  state.counters["kept_error"] = kept_error;
}
BENCHMARK(BM_OrderSearchFromGivenPoles)->Unit(benchmark::kMillisecond);

}  // namespace
