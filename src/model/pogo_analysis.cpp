#include "lvstab/model/pogo_analysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/pogo/state_space_fit.h"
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

/// The nodes of R's force rows (tank, pump and thrust nodes) and of its velocity columns, each
/// once, in that order: the boundary DOFs kept by the Craig–Bampton reduction.
std::vector<std::string> couplingNodes(const propulsion::Network& network) {
  std::vector<std::string> candidates = network.forceNodes();
  candidates.insert(candidates.end(), network.velocityNodes().begin(),
                    network.velocityNodes().end());
  std::vector<std::string> kept;
  for (const std::string& n : candidates) {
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
  if (overrides.margins) options.margins = *overrides.margins;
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

namespace {

/// The dense coupled solvers' largest structure (pogo::coupledProblem's default).
constexpr Eigen::Index kDenseCoupledDofs = 3000;
/// Dense n x n matrices the coupled problem holds (M, C, K and their scaled copies).
constexpr double kDenseCoupledMatrices = 6.0;
constexpr double kBytesPerNumber = 8.0;

/// The reduction the vehicle asks for: none, or the options (cut-off, minimum modes).
struct ReductionPlan {
  bool reduce = false;
  bool automatic = false;
  structure::ReductionOptions options;
};

ReductionPlan planReduction(const model::Vehicle& vehicle, double fmax_hz) {
  const PogoSettings& pogo = vehicle.pogo;
  ReductionPlan plan;
  const Eigen::Index n = vehicle.structure->size();
  const bool automatic = pogo.reduction == ReductionChoice::kAuto ||
                         (pogo.reduction == ReductionChoice::kDefault && n > kAutoReductionDofs);
  if (automatic) {
    plan.reduce = true;
    plan.automatic = true;
    plan.options.cutoff_frequency_hz = kAutoCutoffOverFmax * fmax_hz;
    plan.options.min_interior_modes = kAutoMinInteriorModes;
  } else if (pogo.reduction == ReductionChoice::kFixed && pogo.reduction_cutoff_hz > 0.0) {
    plan.reduce = true;
    plan.options.cutoff_frequency_hz = pogo.reduction_cutoff_hz;
  }
  return plan;
}

std::string cutoffDescription(const ReductionPlan& plan) {
  return plan.automatic ? fmt::format("the automatic cut-off {:g} Hz ({:g} x fmax)",
                                      plan.options.cutoff_frequency_hz, kAutoCutoffOverFmax)
                        : fmt::format("the cut-off {:g} Hz", plan.options.cutoff_frequency_hz);
}

/// The check reduction: this multiple of the cut-off, and at least this many more modes than
/// the reduction used (or as many again, when more).
constexpr double kCheckCutoffFactor = 2.0;
constexpr Eigen::Index kMinExtraCheckModes = 4;
/// The reported effect is this multiple of the change from the reduction used to the check:
/// a bound on the reduction's own error when the check's error is at most half of it.
constexpr double kEffectSafetyFactor = 2.0;

/// Refuses, before anything dense is allocated, a structure too large to leave unreduced.
void checkUnreduced(const model::Vehicle& vehicle) {
  const Eigen::Index n = vehicle.structure->size();
  if (n <= kDenseCoupledDofs) return;
  const double bytes =
      kDenseCoupledMatrices * kBytesPerNumber * static_cast<double>(n) * static_cast<double>(n);
  throw InputError(fmt::format(
      "{}: pogo.reduction_cutoff_hz: expected auto or a cut-off in Hz for this structure, "
      "found {}: the structure has {} DOFs; its dense coupled matrices would need {:.2f} GB "
      "and the dense solvers take at most {} DOFs; use `reduction_cutoff_hz: auto` (the "
      "default above {} DOFs)",
      sourceName(vehicle), vehicle.pogo.reduction_cutoff_hz, n, bytes / 1e9, kDenseCoupledDofs,
      kAutoReductionDofs));
}

/// The estimate of the reduction asked for; refuses it above the memory limit.
structure::ReductionEstimate checkMemory(const model::Vehicle& vehicle, const ReductionPlan& plan,
                                         const std::vector<std::string>& kept) {
  const structure::ReductionEstimate e =
      structure::estimateCraigBampton(*vehicle.structure, kept, plan.options);
  if (!(e.bytes > plan.options.max_memory_bytes)) return e;
  throw InputError(fmt::format(
      "{}: pogo.reduction_cutoff_hz: the structure has {} DOFs and {} fixed-interface modes "
      "at or below {}; the Craig–Bampton reduction's dense arrays would need {:.2f} GB, above "
      "the limit of {:.2f} GB; expected a lower cut-off{}",
      sourceName(vehicle), vehicle.structure->size(), e.interior_modes, cutoffDescription(plan),
      e.bytes / 1e9, plan.options.max_memory_bytes / 1e9,
      plan.automatic ? " (set reduction_cutoff_hz, or lower pogo.fmax_hz)" : ""));
}

/// The reduction used (nullopt: none), the finer check reduction when asked and affordable,
/// and what the report says of them so far.
struct ChosenStructure {
  std::optional<structure::ReducedStructure> reduced;
  std::optional<structure::ReducedStructure> check;
  ReductionReport report;
};

ChosenStructure chooseStructure(const model::Vehicle& vehicle, double fmax_hz, bool with_check) {
  const ReductionPlan plan = planReduction(vehicle, fmax_hz);
  ChosenStructure out;
  out.report.full_dofs = vehicle.structure->size();
  if (!plan.reduce) {
    checkUnreduced(vehicle);
    return out;
  }
  const std::vector<std::string> kept = couplingNodes(*vehicle.propulsion);
  const structure::ReductionEstimate e = checkMemory(vehicle, plan, kept);
  structure::ReductionOptions finer = plan.options;
  finer.cutoff_frequency_hz *= kCheckCutoffFactor;
  finer.min_interior_modes = e.interior_modes + std::max(e.interior_modes, kMinExtraCheckModes);
  const bool check = with_check && e.interior_modes >= 0 &&
                     structure::estimateCraigBampton(*vehicle.structure, kept, finer).bytes <=
                         finer.max_memory_bytes;
  if (check) {
    // One reduction: the one used is the check's lowest modes (keepInteriorModes).
    out.check = structure::reduceCraigBampton(*vehicle.structure, kept, finer);
    out.reduced = structure::keepInteriorModes(*out.check, e.interior_modes);
  } else {
    out.reduced = structure::reduceCraigBampton(*vehicle.structure, kept, plan.options);
  }
  out.report.reduced = true;
  out.report.automatic = plan.automatic;
  out.report.cutoff_hz = plan.options.cutoff_frequency_hz;
  out.report.interior_modes = out.reduced->interior_modes.size();
  return out;
}

/// max over the band roots of `result` of the relative distance to the nearest root of `check`.
double largestRootChange(const PogoResult& result, const PogoResult& check) {
  double change = 0.0;
  for (const Root& r : result.roots) {
    if (r.kind != RootKind::kBand) continue;
    double nearest = std::numeric_limits<double>::infinity();
    for (const Root& q : check.roots) nearest = std::min(nearest, std::abs(q.s - r.s));
    change = std::max(change, nearest / std::abs(r.s));
  }
  return change;
}

/// The effect of the reduction: the analysis again on the finer check reduction.
void estimateEffect(const model::Vehicle& vehicle, const ChosenStructure& chosen,
                    const PogoOptions& options, const PogoResult& result, ReductionReport& report) {
  if (!chosen.check || result.status == PogoStatus::kFailed) return;
  const structure::ReducedStructure& finer = *chosen.check;
  if (finer.interior_modes.size() <= report.interior_modes) return;
  const PogoResult check = analyze(coupledProblem(finer.model, *vehicle.propulsion), options);
  report.check_interior_modes = finer.interior_modes.size();
  report.check_cutoff_hz = kCheckCutoffFactor * report.cutoff_hz;
  if (check.status == PogoStatus::kFailed) return;
  report.effect = kEffectSafetyFactor * largestRootChange(result, check);
}

}  // namespace

CoupledProblem coupledProblem(const model::Vehicle& vehicle) {
  requireCoupledSections(vehicle);
  const ChosenStructure chosen = chooseStructure(vehicle, vehicle.pogo.options.band.fmax_hz, false);
  if (!chosen.reduced) return coupledProblem(*vehicle.structure, *vehicle.propulsion);
  return coupledProblem(chosen.reduced->model, *vehicle.propulsion);
}

VehicleAnalysis analyze(const model::Vehicle& vehicle, const Overrides& overrides) {
  requireCoupledSections(vehicle);
  PogoOptions options = resolveOptions(vehicle, overrides);
  useStateSpaceFit(*vehicle.propulsion, options);  // a general lumped network: R exactly
  const ChosenStructure chosen = chooseStructure(vehicle, options.band.fmax_hz, true);
  const structure::StructuralModel& used =
      chosen.reduced ? chosen.reduced->model : *vehicle.structure;
  const std::shared_ptr<const CoupledProblem> problem =
      std::make_shared<const CoupledProblem>(coupledProblem(used, *vehicle.propulsion));
  VehicleAnalysis out;
  out.problem = problem;
  out.coupled_dofs = problem->size();
  out.reduced = chosen.report.reduced;
  out.reduction = chosen.report;
  out.result = analyze(*problem, options, feedSystemMaxFrequencyHz(*vehicle.propulsion));
  estimateEffect(vehicle, chosen, options, out.result, out.reduction);
  out.lumping = propulsion::checkLumping(*vehicle.propulsion, options.band.fmax_hz);
  return out;
}

}  // namespace lvstab::pogo
