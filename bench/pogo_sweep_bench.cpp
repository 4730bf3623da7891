// lvstab pogo — the sweep along the flight against separate analyses, in the same run:
// the default vehicle (examples/stage1_60s.yaml) over 0-150 s every second (151 times), its
// structural stiffness rising by 40 % over the burn (the structural frequencies sweep through
// the feed modes). The 151 coupled problems are built before the clock starts, so both sides
// time the analysis alone. Counters: sweep_ms, separate_ms, sweep_over_separate (target
// < 0.2), fit iterations per time (warm-started sweep, and cold).
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/sweep.h"
#include "lvstab/pogo/vehicle.h"

namespace {

using namespace lvstab;

constexpr double kStiffeningShare = 0.4;  ///< K(t) = (1 + 0.4 t / 150 s) K
constexpr double kBurnS = 150.0;

struct Schedule {
  pogo::PogoOptions options;
  std::vector<double> times_s;
  std::vector<pogo::CoupledProblem> problems;
};

Schedule defaultSchedule() {
  const model::Vehicle v =
      model::loadVehicle(std::string(LVSTAB_SOURCE_DIR) + "/examples/stage1_60s.yaml");
  const pogo::CoupledProblem base = pogo::coupledProblem(*v.structure, *v.propulsion);
  Schedule s;
  s.options = v.pogo.options;
  s.times_s = pogo::sweepTimes(0.0, 1.0, kBurnS);
  for (const double t : s.times_s) {
    const double factor = 1.0 + kStiffeningShare * t / kBurnS;
    s.problems.emplace_back(base.mass(), base.damping(), factor * base.stiffness(), base.dofs(),
                            [base](Complex z) { return base.impedance(z); });
  }
  return s;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// range(0): 1 with margins at every time (both sides), 0 without. range(1): 1 the sweep is
/// told that R is the same at every time (SweepOptions::constant_impedance, as the model layer
/// sets it for a vehicle whose propulsion section is not scheduled; true here, R is one
/// function), 0 not (every time runs the fast method).
void BM_PogoSweep151(benchmark::State& state) {
  const Schedule s = defaultSchedule();
  const pogo::MarginScope margins =
      state.range(0) != 0 ? pogo::MarginScope::kBand : pogo::MarginScope::kNone;
  pogo::PogoOptions options = s.options;
  options.margins = margins;
  // The baseline: 151 separate one-time analyses (as `lvstab pogo` at each time).
  const auto t_separate = std::chrono::steady_clock::now();
  int cold_iterations = 0;
  for (const pogo::CoupledProblem& p : s.problems) {
    const pogo::PogoResult r = pogo::analyze(p, options);
    cold_iterations += r.fast->fit_total_iterations;
  }
  const double separate_s = secondsSince(t_separate);
  pogo::SweepOptions so;
  so.times_s = s.times_s;
  so.margins = margins;
  so.constant_impedance = state.range(1) != 0;
  double sweep_s = 0.0;
  double warm_iterations = 0.0;
  int continued = 0;
  int fallbacks = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const pogo::SweepResult r =
        pogo::sweep([&s](double t) { return s.problems[static_cast<std::size_t>(std::lround(t))]; },
                    options, so);
    sweep_s = secondsSince(t0);
    warm_iterations = r.meanFitIterations();
    continued = r.continued_steps;
    fallbacks = r.continuation_fallbacks;
    benchmark::DoNotOptimize(r.modes.size());
  }
  state.counters["continued"] = continued;
  state.counters["continued_afresh"] = fallbacks;
  state.counters["sweep_ms"] = 1e3 * sweep_s;
  state.counters["separate_ms"] = 1e3 * separate_s;
  state.counters["sweep_over_separate"] = sweep_s / separate_s;
  state.counters["fit_iterations_per_time"] = warm_iterations;
  state.counters["cold_fit_iterations_per_time"] =
      static_cast<double>(cold_iterations) / static_cast<double>(s.problems.size());
}
BENCHMARK(BM_PogoSweep151)
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// The same against a model whose feed system moves with time too
/// (examples/stage1_pogo_sweep.yaml: tank-bottom masses, liquid heights, pump inlet pressure
/// over the burn), without margins: every time's fit relocates the previous poles once.
void BM_PogoSweepScheduled151(benchmark::State& state) {
  const model::ScheduledVehicle v = model::ScheduledVehicle::load(
      std::string(LVSTAB_SOURCE_DIR) + "/examples/stage1_pogo_sweep.yaml");
  const std::vector<double> times = pogo::sweepTimes(0.0, 1.0, kBurnS);
  std::vector<pogo::CoupledProblem> problems;
  for (const double t : times) problems.push_back(pogo::coupledProblem(v.at(t)));
  pogo::PogoOptions options = pogo::resolveOptions(v.at(times.front()), pogo::Overrides{});
  options.method = pogo::Method::kExact;
  options.margins = pogo::MarginScope::kNone;
  const auto t_separate = std::chrono::steady_clock::now();
  for (const pogo::CoupledProblem& p : problems)
    benchmark::DoNotOptimize(pogo::analyze(p, options));
  const double separate_s = secondsSince(t_separate);
  pogo::SweepOptions so;
  so.times_s = times;
  so.margins = options.margins;
  double sweep_s = 0.0;
  double iterations = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const pogo::SweepResult r = pogo::sweep(
        [&problems](double t) { return problems[static_cast<std::size_t>(std::lround(t))]; },
        options, so);
    sweep_s = secondsSince(t0);
    iterations = r.meanFitIterations();
  }
  state.counters["sweep_ms"] = 1e3 * sweep_s;
  state.counters["separate_ms"] = 1e3 * separate_s;
  state.counters["sweep_over_separate"] = sweep_s / separate_s;
  state.counters["fit_iterations_per_time"] = iterations;
}
BENCHMARK(BM_PogoSweepScheduled151)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

namespace {

/// The sweep without margins, its time split by stage (summed over the 151 times, ms) and the
/// evaluations of R(s) per time.
void BM_PogoSweep151Stages(benchmark::State& state) {
  const Schedule s = defaultSchedule();
  pogo::PogoOptions options = s.options;
  options.margins = state.range(0) != 0 ? pogo::MarginScope::kBand : pogo::MarginScope::kNone;
  pogo::SweepOptions so;
  so.times_s = s.times_s;
  so.margins = options.margins;
  long evaluations = 0;
  const auto counted = [&s, &evaluations](double t) {
    const pogo::CoupledProblem& p = s.problems[static_cast<std::size_t>(std::lround(t))];
    return p.withImpedance([&p, &evaluations](Complex z) {
      ++evaluations;
      return p.impedance(z);
    });
  };
  pogo::SweepResult r;
  for (auto _ : state) {
    evaluations = 0;
    r = pogo::sweep(counted, options, so);
  }
  double fit = 0.0, eigen = 0.0, refine = 0.0, count = 0.0, total = 0.0;
  double contour = 0.0;
  for (const pogo::SweepStep& step : r.steps) {
    total += step.seconds;
    if (step.result.fast) {
      fit += step.result.fast->fit_seconds;
      eigen += step.result.fast->eigen_seconds;
    }
    if (step.result.exact) {
      refine += step.result.exact->refine_seconds;
      count += step.result.exact->completeness_seconds;
      contour += step.result.exact->completeness.contour_evaluations;
    }
  }
  const double n = static_cast<double>(r.steps.size());
  state.counters["fit_ms"] = 1e3 * fit;
  state.counters["eigen_ms"] = 1e3 * eigen;
  state.counters["refine_ms"] = 1e3 * refine;
  state.counters["count_ms"] = 1e3 * count;
  state.counters["rest_ms"] = 1e3 * (total - fit - eigen - refine - count);
  state.counters["R_evals_per_time"] = static_cast<double>(evaluations) / n;
  state.counters["contour_evals_per_time"] = contour / n;
  state.counters["fit_iterations_per_time"] = r.meanFitIterations();
}
BENCHMARK(BM_PogoSweep151Stages)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
