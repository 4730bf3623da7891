// Modes of free–free uniform bars below a cut-off: sparse shift-invert Lanczos at 1,000 and
// 10,000 DOFs, and the dense solver at 1,000 DOFs for comparison.
//   ./build/lvstab_bench --benchmark_filter=Structure
#include <cmath>
#include <string>

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include "lvstab/model/vehicle_file.h"
#include "lvstab/structure/craig_bampton.h"
#include "lvstab/structure/modal_analysis.h"
#include "lvstab/structure/structure_reader.h"

namespace {

using lvstab::structure::ModalMethod;
using lvstab::structure::ModalOptions;
using lvstab::structure::ModalResult;
using lvstab::structure::StructuralModel;

constexpr double kLength = 40.0;
constexpr double kEa = 2.0e10;
constexpr double kMassPerLength = 1000.0;

StructuralModel bar(int dofs) {
  const std::string yaml = fmt::format(
      "structure:\n  bars:\n    stations:\n"
      "      - {{id: aft, position: 0.0, mass_per_length: {}, EA: {}, elements: {}}}\n"
      "      - {{id: nose, position: {}}}\n",
      kMassPerLength, kEa, dofs - 1, kLength);
  const auto doc = lvstab::model::openVehicleText(yaml, "bench.yaml");
  std::optional<StructuralModel> model =
      lvstab::structure::readStructure(doc->root().child("structure"));
  doc->throwIfProblems();
  return std::move(*model);
}

/// The first `modes` elastic modes of the bar are below the cut-off (f_j = j a / 2L).
double cutoffHz(int modes) {
  return (modes + 0.5) * std::sqrt(kEa / kMassPerLength) / (2.0 * kLength);
}

void runModes(benchmark::State& state, ModalMethod method) {
  const StructuralModel model = bar(static_cast<int>(state.range(0)));
  ModalOptions options;
  options.method = method;
  options.cutoff_frequency_hz = cutoffHz(static_cast<int>(state.range(1)));
  Eigen::Index found = 0;
  for (auto _ : state) {
    const ModalResult modes = lvstab::structure::computeModes(model, options);
    if (!modes.ok()) state.SkipWithError(modes.briefReport().c_str());
    found = modes.size();
    benchmark::DoNotOptimize(modes.omega_squared.data());
  }
  state.counters["dofs"] = static_cast<double>(model.size());
  state.counters["modes"] = static_cast<double>(found);
}

void StructureModesSparse(benchmark::State& state) { runModes(state, ModalMethod::kSparse); }
void StructureModesDense(benchmark::State& state) { runModes(state, ModalMethod::kDense); }

void StructureCraigBampton(benchmark::State& state) {
  const StructuralModel model = bar(static_cast<int>(state.range(0)));
  lvstab::structure::ReductionOptions options;
  options.cutoff_frequency_hz = cutoffHz(40);
  for (auto _ : state) {
    const lvstab::structure::ReducedStructure r =
        lvstab::structure::reduceCraigBampton(model, {"aft", "aft+100", "nose"}, options);
    benchmark::DoNotOptimize(r.transformation.data());
  }
}

}  // namespace

// Args: {DOFs, elastic modes below the cut-off}.
BENCHMARK(StructureModesSparse)
    ->Args({1000, 20})
    ->Args({10000, 20})
    ->Args({10000, 50})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(StructureModesDense)->Args({1000, 20})->Unit(benchmark::kMillisecond);
BENCHMARK(StructureCraigBampton)->Arg(10000)->Unit(benchmark::kMillisecond);
