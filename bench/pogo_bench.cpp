// lvstab pogo — benchmarks: direct, fast and exact on the shipped examples, and on bar
// structures of 200, 1,000 and 5,000 DOFs with the default example's feed line (the larger
// two after Craig–Bampton reduction keeping the coupling DOFs).
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "lvstab/model/vehicle_file.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/vehicle.h"
#include "lvstab/propulsion/reader.h"
#include "lvstab/structure/craig_bampton.h"
#include "lvstab/structure/structure_reader.h"

namespace {

using namespace lvstab;

struct Vehicle {
  std::unique_ptr<structure::StructuralModel> structure;
  std::unique_ptr<propulsion::FeedSystem> feed;
  pogo::PogoOptions options;
};

Vehicle loadText(const std::string& text, const std::string& name) {
  const auto doc = model::openVehicleText(text, name);
  Vehicle v;
  auto s = structure::readStructure(doc->root().child("structure"));
  auto f =
      propulsion::readPropulsion(doc->root().child("propulsion"), s ? &s->dofLabels() : nullptr);
  doc->throwIfProblems();
  v.structure = std::make_unique<structure::StructuralModel>(std::move(*s));
  v.feed = std::make_unique<propulsion::FeedSystem>(std::move(*f));
  return v;
}

Vehicle loadExample(const std::string& file) {
  const auto doc = model::openVehicleFile(std::string(LVSTAB_SOURCE_DIR) + "/examples/" + file);
  Vehicle v;
  auto s = structure::readStructure(doc->root().child("structure"));
  auto f =
      propulsion::readPropulsion(doc->root().child("propulsion"), s ? &s->dofLabels() : nullptr);
  auto p = pogo::readPogoSettings(doc->root().child("pogo"));
  doc->throwIfProblems();
  v.structure = std::make_unique<structure::StructuralModel>(std::move(*s));
  v.feed = std::make_unique<propulsion::FeedSystem>(std::move(*f));
  v.options = p->options;
  return v;
}

const char* kExamples[] = {"stage1_60s.yaml", "stage1_60s_distributed.yaml",
                           "stage1_60s_unstable.yaml"};

void runMethod(benchmark::State& state, pogo::Method method) {
  const Vehicle v = loadExample(kExamples[state.range(0)]);
  const pogo::CoupledProblem problem = pogo::coupledProblem(*v.structure, *v.feed);
  pogo::PogoOptions options = v.options;
  options.method = method;
  int roots = 0;
  for (auto _ : state) {
    const pogo::PogoResult r = pogo::analyze(problem, options);
    roots = r.bandRootCount();
    benchmark::DoNotOptimize(roots);
  }
  state.SetLabel(kExamples[state.range(0)]);
  state.counters["band_roots"] = roots;
}

void BM_PogoFast(benchmark::State& state) { runMethod(state, pogo::Method::kFast); }
void BM_PogoExact(benchmark::State& state) { runMethod(state, pogo::Method::kExact); }
void BM_PogoDirect(benchmark::State& state) { runMethod(state, pogo::Method::kDirect); }
BENCHMARK(BM_PogoFast)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PogoExact)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PogoDirect)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// The ratio: direct time / exact time on each example, both the median of 9 runs
// (counter direct_over_exact); the benchmark's own time is one exact + one direct run.
void BM_PogoDirectOverExact(benchmark::State& state) {
  const Vehicle v = loadExample(kExamples[state.range(0)]);
  const pogo::CoupledProblem problem = pogo::coupledProblem(*v.structure, *v.feed);
  const auto median = [&](pogo::Method method) {
    pogo::PogoOptions options = v.options;
    options.method = method;
    std::vector<double> seconds;
    for (int k = 0; k < 9; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const pogo::PogoResult r = pogo::analyze(problem, options);
      benchmark::DoNotOptimize(r.bandRootCount());
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::nth_element(seconds.begin(), seconds.begin() + 4, seconds.end());
    return seconds[4];
  };
  double exact_s = 0.0;
  double direct_s = 0.0;
  for (auto _ : state) {
    exact_s = median(pogo::Method::kExact);
    direct_s = median(pogo::Method::kDirect);
  }
  state.SetLabel(kExamples[state.range(0)]);
  state.counters["exact_ms"] = 1e3 * exact_s;
  state.counters["direct_ms"] = 1e3 * direct_s;
  state.counters["direct_over_exact"] = direct_s / exact_s;
}
BENCHMARK(BM_PogoDirectOverExact)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(1);

// A uniform bar of 40 m (aft end at the engines), n DOFs, with the default feed line: the
// tank bottom at 40 %, the pump next to the engine mount. Liquid mass lumped on the tank
// bottom (1.09e5 kg), 2 % modal damping (Rayleigh-equivalent: beta K, to keep C assembled).
std::string barVehicle(int dofs) {
  std::ostringstream os;
  const int elements = dofs - 1;
  const int e1 = 1;
  const int e2 = static_cast<int>(0.4 * elements) - 1;
  const int e3 = elements - e1 - e2;
  os << "structure:\n  bars:\n    mass: lumped\n    stations:\n"
     << "      - {id: engine_mount, position: 0.0, mass_per_length: 2500.0, EA: 6.0e10, elements: "
     << e1 << ", mass: 9000.0}\n"
     << "      - {id: lox_pump, position: 0.4, mass_per_length: 2500.0, EA: 6.0e10, elements: "
     << e2 << ", mass: 1800.0}\n"
     << "      - {id: lox_tank_bottom, position: 16.0, mass_per_length: 2500.0, EA: 6.0e10, "
        "elements: "
     << e3 << ", mass: 110000.0}\n"
     << "      - {id: nose, position: 40.0, mass: 6000.0}\n"
     << "  damping: {rayleigh: {alpha: 0.0, beta: 1.0e-4}}\n";
  // The feed system of issue 3's reference example, from the shipped test data.
  std::ifstream feed(std::string(LVSTAB_SOURCE_DIR) +
                     "/tests/data/propulsion/lox_four_engines.yaml");
  std::ostringstream feed_buffer;
  feed_buffer << feed.rdbuf();
  const std::string feed_text = feed_buffer.str();
  os << feed_text.substr(feed_text.find("propulsion:"));
  return os.str();
}

// state.range(0): DOFs; range(1): 1 = Craig–Bampton reduction (cut-off 150 Hz), 0 = full;
// range(2): method (0 fast, 1 exact, 2 direct).
void BM_PogoBar(benchmark::State& state) {
  const int dofs = static_cast<int>(state.range(0));
  const bool reduce = state.range(1) != 0;
  const pogo::Method methods[] = {pogo::Method::kFast, pogo::Method::kExact, pogo::Method::kDirect};
  const pogo::Method method = methods[state.range(2)];
  const Vehicle v = loadText(barVehicle(dofs), "bar" + std::to_string(dofs));
  pogo::PogoOptions options;
  options.method = method;
  int roots = 0;
  double reduce_s = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<structure::ReducedStructure> reduced;
    const structure::StructuralModel* used = v.structure.get();
    if (reduce) {
      structure::ReductionOptions ro;
      ro.cutoff_frequency_hz = 150.0;
      reduced = structure::reduceCraigBampton(*v.structure,
                                              {"lox_tank_bottom", "lox_pump", "engine_mount"}, ro);
      used = &reduced->model;
    }
    reduce_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const pogo::CoupledProblem problem = pogo::coupledProblem(*used, *v.feed, 6000);
    const pogo::PogoResult r = pogo::analyze(problem, options);
    roots = r.bandRootCount();
    benchmark::DoNotOptimize(roots);
  }
  state.SetLabel(pogo::toString(method));
  state.counters["band_roots"] = roots;
  state.counters["reduction_s"] = reduce_s;
}
BENCHMARK(BM_PogoBar)
    ->ArgsProduct({{200}, {0}, {0, 1, 2}})
    ->ArgsProduct({{200, 1000, 5000}, {1}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// How much the Craig–Bampton reduction (cut-off 150 Hz) changes the band roots of the 200-DOF
// bar: counter max_relative_change = max over full-model band roots of
// min |s_reduced - s_full| / |s_full|.
void BM_PogoReductionChange(benchmark::State& state) {
  const Vehicle v = loadText(barVehicle(200), "bar200");
  pogo::PogoOptions options;
  options.method = pogo::Method::kExact;
  double change = 0.0;
  for (auto _ : state) {
    const pogo::PogoResult full =
        pogo::analyze(pogo::coupledProblem(*v.structure, *v.feed), options);
    structure::ReductionOptions ro;
    ro.cutoff_frequency_hz = 150.0;
    const structure::ReducedStructure reduced = structure::reduceCraigBampton(
        *v.structure, {"lox_tank_bottom", "lox_pump", "engine_mount"}, ro);
    const pogo::PogoResult small =
        pogo::analyze(pogo::coupledProblem(reduced.model, *v.feed), options);
    change = 0.0;
    for (const pogo::Root& r : full.roots) {
      if (r.kind != pogo::RootKind::kBand) continue;
      double best = std::numeric_limits<double>::infinity();
      for (const pogo::Root& q : small.roots)
        best = std::min(best, std::abs(q.s - r.s) / std::abs(r.s));
      change = std::max(change, best);
    }
  }
  state.counters["max_relative_change"] = change;
}
BENCHMARK(BM_PogoReductionChange)->Unit(benchmark::kMillisecond)->Iterations(1);

// Issue 17: `lvstab pogo` on a 10,000-DOF bar with the default feed line and no reduction key
// (automatic Craig–Bampton reduction, its effect estimated), whole process, against the same
// command on the shipped 10-DOF example in the same run. Counters: seconds of each (median of
// 5) and their ratio.
double wholeProcessSeconds(const std::string& model_path) {
  const std::string command =
      std::string(LVSTAB_BINARY_DIR) + "/lvstab pogo '" + model_path + "' > /dev/null 2>&1";
  std::vector<double> seconds;
  for (int i = 0; i < 5; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const int status = std::system(command.c_str());  // NOLINT(cert-env33-c): the benchmark
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (status != 0) return std::numeric_limits<double>::quiet_NaN();
  }
  std::nth_element(seconds.begin(), seconds.begin() + 2, seconds.end());
  return seconds[2];
}

void BM_PogoAutoReductionWholeProcess(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lvstab_bench_bar";
  std::filesystem::create_directories(dir);
  const std::filesystem::path bar = dir / "bar10000.yaml";
  {
    std::ofstream out(bar);
    out << barVehicle(10000);
  }
  const std::string example = std::string(LVSTAB_SOURCE_DIR) + "/examples/stage1_60s.yaml";
  double bar_s = 0.0;
  double example_s = 0.0;
  for (auto _ : state) {
    example_s = wholeProcessSeconds(example);
    bar_s = wholeProcessSeconds(bar.string());
  }
  state.counters["bar10000_s"] = bar_s;
  state.counters["example10_s"] = example_s;
  state.counters["bar_over_example"] = bar_s / example_s;
}
BENCHMARK(BM_PogoAutoReductionWholeProcess)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
