// lvstab — POGO analysis of a whole vehicle: what `lvstab pogo` does, as one library call.
//
// The vehicle's structure (Craig–Bampton reduced keeping the tank, pump and chamber nodes when
// pogo.reduction_cutoff_hz > 0) and feed system make the coupled problem of seed eq. 11; the
// `pogo:` settings, with the overrides applied, choose the method and the band.
//
//   const model::Vehicle v = model::loadVehicle("examples/stage1_60s.yaml");
//   pogo::Overrides o;
//   o.method = pogo::Method::kFast;
//   const pogo::VehicleAnalysis a = pogo::analyze(v, o);
//   if (!a.result.stable) ...
#pragma once

#include <optional>
#include <vector>

#include "lvstab/model/vehicle.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/propulsion/lumping.h"

namespace lvstab::pogo {

/// Settings that replace the vehicle's `pogo:` values when set (the command line's options).
struct Overrides {
  std::optional<Method> method;
  std::optional<double> fmin_hz;
  std::optional<double> fmax_hz;
  std::optional<int> fit_order;
  std::optional<double> fit_tolerance;
};

/// The options of the analysis: the vehicle's `pogo:` settings with the overrides applied,
/// validated. Throws InputError for invalid options, and for a feed system with a measured
/// element (R(s) known only on the imaginary axis) with any method but fast.
PogoOptions resolveOptions(const model::Vehicle& vehicle, const Overrides& overrides = {});

/// The coupled problem of the vehicle (reduced when pogo.reduction_cutoff_hz > 0). Throws
/// InputError when the vehicle has no structure or no propulsion, and as
/// coupledProblem(structure, feed) does.
CoupledProblem coupledProblem(const model::Vehicle& vehicle);

/// What the analysis of a vehicle gives.
struct VehicleAnalysis {
  PogoResult result;              ///< result.options: the options used
  Eigen::Index coupled_dofs = 0;  ///< structural DOFs of the coupled problem
  bool reduced = false;           ///< the structure was Craig–Bampton reduced
  /// Each lumped line's own modes against the distributed line's, up to the band's fmax.
  std::vector<propulsion::LumpingCheck> lumping;
};

/// resolveOptions(), coupledProblem(), then analyze(problem, options).
VehicleAnalysis analyze(const model::Vehicle& vehicle, const Overrides& overrides = {});

}  // namespace lvstab::pogo
