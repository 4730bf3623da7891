// lvstab dispersion throughput: N samples of the default example (stage1_60s with
// examples/stage1_60s_dispersions.yaml), the same samples on 1 and on 2 oneTBB threads in one
// iteration, so that the speed-up is a ratio measured in the same run (the machine is shared:
// the load average at the start is reported too):
//   build/lvstab_bench --benchmark_filter=Dispersion
// Counters: seconds_1_thread, seconds_2_threads, speedup (= their ratio), ms_per_sample_1
// (one thread), extrapolated_10000_s (10,000 samples on 2 threads at the measured rate),
// load_average_1min, and what the run got of the machine: cpu_per_wall_2_threads (CPU seconds
// of the process per wall second on 2 threads: 2 when both threads ran throughout),
// cpu_ms_per_sample_1 and cpu_ms_per_sample_2 (equal when the two cores do not slow each other
// down). BM_DispersionSample{Text,Vehicle,Analysis}: the parts of one sample (its
// re-emitted text; the vehicle read from the file's text with the values written over their
// numbers (ModelDocument::sampleText) and, as baseline, from the re-emitted text; its
// warm-started POGO analysis), CPU time.
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/uncertainty/dispersion.h"

namespace {

namespace u = lvstab::uncertainty;

constexpr double kReferenceSamples = 10000.0;  ///< the issue's figure: 10,000 in < 30 s

double loadAverage() {
  double load[1] = {0.0};
  return getloadavg(load, 1) == 1 ? load[0] : -1.0;
}

struct Setup {
  u::ModelDocument doc = u::ModelDocument::load(LVSTAB_SOURCE_DIR "/examples/stage1_60s.yaml");
  u::DispersionSpec spec;
  u::NominalAnalysis nominal;
  Setup() {
    std::ifstream in(LVSTAB_SOURCE_DIR "/examples/stage1_60s_dispersions.yaml");
    std::ostringstream text;
    text << in.rdbuf();
    spec = u::parseDispersions(text.str(), "dispersions", doc);
    nominal = u::nominalAnalysis(doc, u::DispersionOptions{});
  }
};

/// CPU time of the whole process (every thread), user + system.
double processCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const auto seconds = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

struct Timing {
  double wall_s = 0.0;
  double cpu_s = 0.0;  ///< of every thread of the process
};

Timing timeSamples(const Setup& s, const u::Sampler& sampler, long n, int threads) {
  const double cpu0 = processCpuSeconds();
  const auto t0 = std::chrono::steady_clock::now();
  benchmark::DoNotOptimize(u::runSamples(s.doc, sampler, s.nominal, 0, n, threads));
  return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
          processCpuSeconds() - cpu0};
}

void BM_DispersionOneVersusTwoThreads(benchmark::State& state) {
  const Setup setup;
  u::DispersionOptions options;
  options.samples = state.range(0);
  const u::Sampler sampler(setup.spec, options);
  const double load = loadAverage();
  Timing one;
  Timing two;
  for (auto _ : state) {
    one = timeSamples(setup, sampler, options.samples, 1);
    two = timeSamples(setup, sampler, options.samples, 2);
    state.SetIterationTime(one.wall_s + two.wall_s);
  }
  const double t1 = one.wall_s;
  const double t2 = two.wall_s;
  const auto n = static_cast<double>(options.samples);
  state.counters["seconds_1_thread"] = t1;
  state.counters["seconds_2_threads"] = t2;
  state.counters["speedup"] = t1 / t2;
  state.counters["ms_per_sample_1"] = 1e3 * t1 / n;
  state.counters["extrapolated_10000_s"] = t2 / n * kReferenceSamples;
  state.counters["load_average_1min"] = load;
  // What the two threads got: CPU seconds per wall second of the 2-thread run (2 when both
  // ran throughout, ~1 when the machine's other load left one core), and the CPU per sample
  // on 1 and on 2 threads (equal when the cores do not slow each other down).
  state.counters["cpu_per_wall_2_threads"] = two.cpu_s / t2;
  state.counters["cpu_ms_per_sample_1"] = 1e3 * one.cpu_s / n;
  state.counters["cpu_ms_per_sample_2"] = 1e3 * two.cpu_s / n;
}
BENCHMARK(BM_DispersionOneVersusTwoThreads)
    ->Arg(200)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseManualTime();

/// The per-sample model of the same example: the sample's text (the parsed file with the
/// values set, re-emitted) and the vehicle read from it (ModelDocument::vehicleWith), against
/// the sample's POGO analysis (samplePogo, warm-started as in runSample).
std::vector<u::Assignment> sampleAssignments(const Setup& s, const u::Sampler& sampler) {
  const std::vector<double> values = sampler.values(0);
  std::vector<u::Assignment> out;
  for (std::size_t j = 0; j < values.size(); ++j)
    out.push_back({s.spec.entries[j].path, values[j]});
  return out;
}

void BM_DispersionSampleText(benchmark::State& state) {
  const Setup setup;
  const u::Sampler sampler(setup.spec, u::DispersionOptions{});
  const std::vector<u::Assignment> a = sampleAssignments(setup, sampler);
  for (auto _ : state) benchmark::DoNotOptimize(setup.doc.textWith(a));
}
BENCHMARK(BM_DispersionSampleText)->Unit(benchmark::kMillisecond);

void BM_DispersionSampleVehicle(benchmark::State& state) {
  const Setup setup;
  const u::Sampler sampler(setup.spec, u::DispersionOptions{});
  const std::vector<u::Assignment> a = sampleAssignments(setup, sampler);
  for (auto _ : state) benchmark::DoNotOptimize(setup.doc.vehicleWith(a));
}
BENCHMARK(BM_DispersionSampleVehicle)->Unit(benchmark::kMillisecond);

/// The same vehicle read from the re-emitted text (textWith: parse, edit the tree, emit), as
/// samples were built before ModelDocument::sampleText: the baseline of the one above.
void BM_DispersionSampleVehicleReemitted(benchmark::State& state) {
  const Setup setup;
  const u::Sampler sampler(setup.spec, u::DispersionOptions{});
  const std::vector<u::Assignment> a = sampleAssignments(setup, sampler);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        lvstab::model::loadVehicleText(setup.doc.textWith(a), setup.doc.name()));
  }
}
BENCHMARK(BM_DispersionSampleVehicleReemitted)->Unit(benchmark::kMillisecond);

void BM_DispersionSampleAnalysis(benchmark::State& state) {
  const Setup setup;
  const u::Sampler sampler(setup.spec, u::DispersionOptions{});
  const lvstab::model::Vehicle v = setup.doc.vehicleWith(sampleAssignments(setup, sampler));
  for (auto _ : state) benchmark::DoNotOptimize(u::samplePogo(v, setup.nominal.warm_start));
}
BENCHMARK(BM_DispersionSampleAnalysis)->Unit(benchmark::kMillisecond);

}  // namespace
