// lvstab dispersion throughput: N samples of the default example (stage1_60s with
// examples/stage1_60s_dispersions.yaml) on 1 and 2 oneTBB threads; compare the two in one run:
//   build/lvstab_bench --benchmark_filter=Dispersion
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/uncertainty/dispersion.h"

namespace {

namespace u = lvstab::uncertainty;

void BM_Dispersion(benchmark::State& state) {
  const u::ModelDocument doc =
      u::ModelDocument::load(LVSTAB_SOURCE_DIR "/examples/stage1_60s.yaml");
  std::ifstream in(LVSTAB_SOURCE_DIR "/examples/stage1_60s_dispersions.yaml");
  std::ostringstream text;
  text << in.rdbuf();
  const u::DispersionSpec spec = u::parseDispersions(text.str(), "dispersions", doc);
  u::DispersionOptions options;
  options.samples = state.range(0);
  const u::Sampler sampler(spec, options);
  std::vector<lvstab::pogo::Root> nominal;
  for (const lvstab::pogo::Root& r : lvstab::pogo::analyze(doc.vehicleWith({})).result.roots) {
    if (r.kind == lvstab::pogo::RootKind::kBand) nominal.push_back(r);
  }
  const auto threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    benchmark::DoNotOptimize(u::runSamples(doc, sampler, nominal, 0, options.samples, threads));
  }
  state.counters["samples_per_s"] = benchmark::Counter(
      static_cast<double>(options.samples), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Dispersion)
    ->Args({1000, 1})
    ->Args({1000, 2})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
