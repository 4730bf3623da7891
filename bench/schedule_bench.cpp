// The cost of a scheduled model's frozen vehicle, ScheduledVehicle::at(t), against reading the
// plain file (loadVehicle, parse included) and against the POGO analysis of one time.
//   ./build/lvstab_bench --benchmark_filter=Schedule
#include <string>

#include <benchmark/benchmark.h>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/scheduled_vehicle.h"

namespace {

const std::string kSweepExample =
    std::string(LVSTAB_SOURCE_DIR) + "/examples/stage1_pogo_sweep.yaml";
const std::string kPlainExample = std::string(LVSTAB_SOURCE_DIR) + "/examples/stage1_60s.yaml";
constexpr double kBurnS = 150.0;

/// at(t) over the burn, one second apart.
void BM_ScheduleAt(benchmark::State& state) {
  const lvstab::model::ScheduledVehicle sv = lvstab::model::ScheduledVehicle::load(kSweepExample);
  double t = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sv.at(t));
    t = t + 1.0 > kBurnS ? 0.0 : t + 1.0;
  }
}
BENCHMARK(BM_ScheduleAt)->Unit(benchmark::kMicrosecond);

/// at(t) of a file without tables: a copy of the plain vehicle.
void BM_ScheduleAtPlain(benchmark::State& state) {
  const lvstab::model::ScheduledVehicle sv = lvstab::model::ScheduledVehicle::load(kPlainExample);
  for (auto _ : state) benchmark::DoNotOptimize(sv.at(60.0));
}
BENCHMARK(BM_ScheduleAtPlain)->Unit(benchmark::kMicrosecond);

/// loadVehicle of the plain first stage (the same size), the parse included.
void BM_ScheduleLoadPlain(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(lvstab::model::loadVehicle(kPlainExample));
}
BENCHMARK(BM_ScheduleLoadPlain)->Unit(benchmark::kMicrosecond);

/// The default (exact) POGO analysis of one time of the scheduled example.
void BM_ScheduleAnalyzeOneTime(benchmark::State& state) {
  const lvstab::model::ScheduledVehicle sv = lvstab::model::ScheduledVehicle::load(kSweepExample);
  const lvstab::model::Vehicle v = sv.at(60.0);
  for (auto _ : state) benchmark::DoNotOptimize(lvstab::pogo::analyze(v));
}
BENCHMARK(BM_ScheduleAnalyzeOneTime)->Unit(benchmark::kMicrosecond);

}  // namespace
