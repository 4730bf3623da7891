#include "lvstab/model/pogo_analysis.h"

#include <algorithm>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/pogo/vehicle.h"
#include "lvstab/structure/craig_bampton.h"

namespace lvstab::pogo {

namespace {

std::string sourceName(const model::Vehicle& vehicle) {
  return vehicle.source.empty() ? std::string("vehicle") : vehicle.source;
}

void requireCoupledSections(const model::Vehicle& vehicle) {
  if (!vehicle.structure || !vehicle.propulsion) {
    throw InputError(
        fmt::format("{}: a POGO analysis needs the 'structure' and 'propulsion' sections",
                    sourceName(vehicle)));
  }
}

/// The tank, pump and chamber nodes, each once, in that order: the boundary DOFs kept by
/// the Craig–Bampton reduction.
std::vector<std::string> couplingNodes(const propulsion::FeedSystem& feed) {
  std::vector<std::string> kept = {feed.tankNode()};
  for (const std::string& n : {feed.pumpNode(), feed.chamberNode()}) {
    if (std::find(kept.begin(), kept.end(), n) == kept.end()) kept.push_back(n);
  }
  return kept;
}

}  // namespace

PogoOptions resolveOptions(const model::Vehicle& vehicle, const Overrides& overrides) {
  PogoOptions options = vehicle.pogo.options;
  if (overrides.method) options.method = *overrides.method;
  if (overrides.fmin_hz) options.band.fmin_hz = *overrides.fmin_hz;
  if (overrides.fmax_hz) options.band.fmax_hz = *overrides.fmax_hz;
  if (overrides.fit_order) options.fast.fit_order = *overrides.fit_order;
  if (overrides.fit_tolerance) options.fast.fit_tolerance = *overrides.fit_tolerance;
  options.validate();
  if (vehicle.propulsion && vehicle.propulsion->hasMeasuredElements() &&
      options.method != Method::kFast) {
    throw InputError(fmt::format(
        "{}: the feed system has a measured element (R(s) known only on the imaginary axis); "
        "only --method fast can use it, found --method {}",
        sourceName(vehicle), toString(options.method)));
  }
  return options;
}

CoupledProblem coupledProblem(const model::Vehicle& vehicle) {
  requireCoupledSections(vehicle);
  const propulsion::FeedSystem& feed = *vehicle.propulsion;
  if (!(vehicle.pogo.reduction_cutoff_hz > 0.0)) return coupledProblem(*vehicle.structure, feed);
  structure::ReductionOptions reduction;
  reduction.cutoff_frequency_hz = vehicle.pogo.reduction_cutoff_hz;
  const structure::ReducedStructure reduced =
      structure::reduceCraigBampton(*vehicle.structure, couplingNodes(feed), reduction);
  return coupledProblem(reduced.model, feed);
}

VehicleAnalysis analyze(const model::Vehicle& vehicle, const Overrides& overrides) {
  requireCoupledSections(vehicle);
  const PogoOptions options = resolveOptions(vehicle, overrides);
  const CoupledProblem problem = coupledProblem(vehicle);
  VehicleAnalysis out;
  out.coupled_dofs = problem.size();
  out.reduced = vehicle.pogo.reduction_cutoff_hz > 0.0;
  out.result = analyze(problem, options, feedSystemMaxFrequencyHz(*vehicle.propulsion));
  out.lumping = propulsion::checkLumping(*vehicle.propulsion, options.band.fmax_hz);
  return out;
}

}  // namespace lvstab::pogo
