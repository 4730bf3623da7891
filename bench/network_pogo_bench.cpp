// lvstab pogo — the exact analysis of the propulsion-network examples (issue 11: the
// two-propellant first stage in under 10 ms on one core), with the one-system default example
// (stage1_60s.yaml) as the baseline measured in the same run.
#include <string>

#include <benchmark/benchmark.h>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/margins.h"

namespace {

using namespace lvstab;

const char* kNetworkExamples[] = {"stage1_60s.yaml", "stage1_lox_kerosene.yaml",
                                  "stage1_lox_kerosene_engine_out.yaml", "core_two_boosters.yaml"};

void BM_PogoExactNetwork(benchmark::State& state) {
  const std::string file = kNetworkExamples[state.range(0)];
  const model::Vehicle v = model::loadVehicle(std::string(LVSTAB_SOURCE_DIR) + "/examples/" + file);
  const pogo::CoupledProblem problem = pogo::coupledProblem(v);
  pogo::PogoOptions options = v.pogo.options;
  options.method = pogo::Method::kExact;
  int roots = 0;
  for (auto _ : state) {
    const pogo::PogoResult r = pogo::analyze(problem, options);
    roots = r.bandRootCount();
    benchmark::DoNotOptimize(roots);
  }
  state.SetLabel(file);
  state.counters["band_roots"] = roots;
  state.counters["R_rows"] = static_cast<double>(problem.dofs().rows());
  state.counters["R_cols"] = static_cast<double>(problem.dofs().cols());
}

}  // namespace

BENCHMARK(BM_PogoExactNetwork)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

namespace {

/// The margins of every band root (gain, phase, damping), range(1) = 0: walked on the exact R
/// (the baseline), 1: walked on the fast method's fit and solved on the exact R (what
/// pogo::analyze does, margins.h).
void BM_PogoMarginsGuided(benchmark::State& state) {
  const std::string file = kNetworkExamples[state.range(0)];
  const model::Vehicle v = model::loadVehicle(std::string(LVSTAB_SOURCE_DIR) + "/examples/" + file);
  const pogo::CoupledProblem problem = pogo::coupledProblem(v);
  pogo::PogoOptions options = v.pogo.options;
  options.margins = pogo::MarginScope::kNone;
  const pogo::PogoResult r = pogo::analyze(problem, options);
  const pogo::CoupledProblem guide = pogo::fittedProblem(problem, r.fast->fit);
  const bool guided = state.range(1) != 0;
  int found = 0;
  for (auto _ : state) {
    found = 0;
    for (const pogo::Root& root : r.roots) {
      if (root.kind != pogo::RootKind::kBand) continue;
      const double w = options.band.omegaMax();
      const pogo::RootMargins m = guided ? pogo::rootMargins(problem, guide, root.s, w)
                                         : pogo::rootMargins(problem, root.s, w);
      found += static_cast<int>(m.gain.found) + static_cast<int>(m.phase.found) +
               static_cast<int>(m.damping.found);
    }
    benchmark::DoNotOptimize(found);
  }
  state.SetLabel(file + (guided ? " guided by the fit" : " on the exact R"));
  state.counters["margins_found"] = found;
}

}  // namespace

BENCHMARK(BM_PogoMarginsGuided)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);
