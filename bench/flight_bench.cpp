// lvstab flight benchmarks: one frozen-time analysis and a full 0-150 s sweep of the
// Greensite fictitious launch vehicle (examples/greensite_lv.yaml).
#include <filesystem>

#include <benchmark/benchmark.h>

#include "lvstab/flight.h"
#include "lvstab/model/vehicle_file.h"

namespace {

lvstab::flight::FlightModel loadModel(const char* relative) {
  const std::filesystem::path path = std::filesystem::path(LVSTAB_SOURCE_DIR) / relative;
  const std::unique_ptr<lvstab::io::Document> doc = lvstab::model::openVehicleFile(path);
  const std::optional<lvstab::flight::FlightModel> m =
      lvstab::flight::readFlight(doc->root().child("flight"));
  doc->throwIfProblems();
  return *m;
}

void BM_FlightFrozenTimeAnalysis(benchmark::State& state) {
  const lvstab::flight::FlightModel m = loadModel("examples/greensite_lv.yaml");
  const lvstab::flight::FrozenPlane p = lvstab::flight::evaluate(m.planes[0], 50.0);
  for (auto _ : state) {
    const lvstab::flight::LoopAnalysis r = lvstab::flight::analyze(p);
    benchmark::DoNotOptimize(r.closed_loop_stable);
  }
}
BENCHMARK(BM_FlightFrozenTimeAnalysis)->Unit(benchmark::kMillisecond);

void BM_FlightSloshEngineAnalysis(benchmark::State& state) {
  const lvstab::flight::FlightModel m = loadModel("examples/flight_slosh_engine.yaml");
  const lvstab::flight::FrozenPlane p = lvstab::flight::evaluate(m.planes[0], 0.0);
  for (auto _ : state) {
    const lvstab::flight::LoopAnalysis r = lvstab::flight::analyze(p);
    benchmark::DoNotOptimize(r.closed_loop_stable);
  }
}
BENCHMARK(BM_FlightSloshEngineAnalysis)->Unit(benchmark::kMillisecond);

// The Greensite 0-150 s sweep every second. Arg 1: L(j omega) in modal form (the default)
// and the frequency grid reused between frozen times; arg 0: one LU of (j omega I - A) per
// frequency and no reuse, the former analysis, as the baseline measured in the same run.
void BM_FlightSweep0To150(benchmark::State& state) {
  const lvstab::flight::FlightModel m = loadModel("examples/greensite_lv.yaml");
  lvstab::flight::AnalysisOptions options;
  const bool fast = state.range(0) != 0;
  options.modal_evaluation = fast;
  for (auto _ : state) {
    int stable = 0;
    lvstab::flight::AnalysisWorkspace workspace;
    for (int t = 0; t <= 150; ++t) {
      const lvstab::flight::FrozenPlane p = lvstab::flight::evaluate(m.planes[0], t);
      const lvstab::flight::LoopAnalysis r = fast ? lvstab::flight::analyze(p, options, workspace)
                                                  : lvstab::flight::analyze(p, options);
      stable += r.closed_loop_stable ? 1 : 0;
    }
    benchmark::DoNotOptimize(stable);
  }
}
BENCHMARK(BM_FlightSweep0To150)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The sampled-data autopilot's sweep (examples/greensite_lv_digital.yaml: T = 10 ms, ZOH,
// computation delay, digital filter), 0-150 s every second, with the workspace reused; the
// continuous Greensite sweep of the same model family as the baseline in the same run.
void flightSweep0To150(benchmark::State& state, const char* model_file) {
  const lvstab::flight::FlightModel m = loadModel(model_file);
  for (auto _ : state) {
    int stable = 0;
    lvstab::flight::AnalysisWorkspace workspace;
    for (int t = 0; t <= 150; ++t) {
      const lvstab::flight::FrozenPlane p = lvstab::flight::evaluate(m.planes[0], t);
      stable += lvstab::flight::analyze(p, {}, workspace).closed_loop_stable ? 1 : 0;
    }
    benchmark::DoNotOptimize(stable);
  }
}

void BM_FlightSweep(benchmark::State& state) {
  flightSweep0To150(state, "examples/greensite_lv.yaml");
}
BENCHMARK(BM_FlightSweep)->Unit(benchmark::kMillisecond);

void BM_FlightSweepSampled(benchmark::State& state) {
  flightSweep0To150(state, "examples/greensite_lv_digital.yaml");
}
BENCHMARK(BM_FlightSweepSampled)->Unit(benchmark::kMillisecond);

void BM_FlightGustResponse(benchmark::State& state) {
  const lvstab::flight::FlightModel m = loadModel("examples/greensite_lv.yaml");
  const lvstab::flight::FrozenPlane p = lvstab::flight::evaluate(m.planes[0], 50.0);
  for (auto _ : state) {
    const lvstab::flight::TimeResponse r =
        lvstab::flight::simulate(p, lvstab::flight::ResponseInput::kGust);
    benchmark::DoNotOptimize(r.samples.data());
  }
}
BENCHMARK(BM_FlightGustResponse)->Unit(benchmark::kMillisecond);

}  // namespace
