// lvstab pogo — the exact analysis of the propulsion-network examples (issue 11: the
// two-propellant first stage in under 10 ms on one core), with the one-system default example
// (stage1_60s.yaml) as the baseline measured in the same run. Second argument: 0 the fast
// method's fit of R, 1 R from the network's state space as pogo::analyze(vehicle) takes it for
// a general lumped network (state_space_fit.h; its construction timed in the loop; the
// one-system example keeps the fit either way). First argument 4: the two-propellant stage with
// its trunks in L-sections instead of pi-sections (the lumping before the eighth session).
#include <fstream>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>

#include "lvstab/model/pogo_analysis.h"
#include "lvstab/model/scheduled_vehicle.h"
#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/margins.h"
#include "lvstab/pogo/state_space_fit.h"

namespace {

using namespace lvstab;

const char* kNetworkExamples[] = {"stage1_60s.yaml", "stage1_lox_kerosene.yaml",
                                  "stage1_lox_kerosene_engine_out.yaml", "core_two_boosters.yaml",
                                  "stage1_lox_kerosene.yaml"};
/// range(0) = this: the two-propellant stage with its trunks in L-sections (the file without
/// `section: pi`: 45 segments for the LOX trunk instead of 10), for the comparison in one run.
constexpr long kLSectionVariant = 4;

model::Vehicle exampleVehicle(long index) {
  const std::string path = std::string(LVSTAB_SOURCE_DIR) + "/examples/" + kNetworkExamples[index];
  if (index != kLSectionVariant) return model::loadVehicle(path);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string pi = ", section: pi";
  for (std::size_t at = yaml.find(pi); at != std::string::npos; at = yaml.find(pi, at))
    yaml.erase(at, pi.size());
  return model::ScheduledVehicle::loadText(yaml, "stage1_lox_kerosene.yaml in L-sections").at(0.0);
}

/// One example (range 0), the fit or the state space (range 1); `solver_only`: no margins and
/// no naming by continuation (the fast and exact methods alone).
void runExactNetwork(benchmark::State& state, bool solver_only) {
  const std::string file = std::string(kNetworkExamples[state.range(0)]) +
                           (state.range(0) == kLSectionVariant ? " in L-sections" : "");
  const model::Vehicle v = exampleVehicle(state.range(0));
  const pogo::CoupledProblem problem = pogo::coupledProblem(v);
  pogo::PogoOptions options = v.pogo.options;
  options.method = pogo::Method::kExact;
  if (solver_only) {
    options.margins = pogo::MarginScope::kNone;
    options.name_roots = false;
  }
  const bool state_space = state.range(1) == 1;
  int roots = 0;
  bool used = false;
  long evaluations = 0;  // of the exact R, in the last iteration
  const pogo::CoupledProblem counted = problem.withImpedance([&problem, &evaluations](Complex z) {
    ++evaluations;
    return problem.impedance(z);
  });
  for (auto _ : state) {
    evaluations = 0;
    pogo::PogoOptions run = options;
    if (state_space) pogo::useStateSpaceFit(*v.propulsion, run);
    const pogo::PogoResult r = pogo::analyze(counted, run);
    roots = r.bandRootCount();
    used = r.fast && r.fast->from_state_space;
    benchmark::DoNotOptimize(roots);
  }
  state.SetLabel(file + (used ? " (state space)" : " (fit)"));
  state.counters["band_roots"] = roots;
  state.counters["R_evals"] = static_cast<double>(evaluations);
  state.counters["R_rows"] = static_cast<double>(problem.dofs().rows());
  state.counters["R_cols"] = static_cast<double>(problem.dofs().cols());
}

/// The whole analysis (the example's margins and the naming of the roots included).
void BM_PogoExactNetwork(benchmark::State& state) { runExactNetwork(state, false); }
/// The fast and exact methods alone.
void BM_PogoExactNetworkSolver(benchmark::State& state) { runExactNetwork(state, true); }

}  // namespace

BENCHMARK(BM_PogoExactNetwork)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PogoExactNetworkSolver)
    ->ArgsProduct({{0, 1, 2, 3}, {0, 1}})
    ->Args({kLSectionVariant, 1})
    ->Unit(benchmark::kMillisecond);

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
