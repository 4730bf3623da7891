// lvstab — POGO analysis of a whole vehicle: what `lvstab pogo` does, as one library call.
//
// The vehicle's structure (Craig–Bampton reduced keeping the tank, pump and chamber nodes, see
// "Reduction" below) and feed system make the coupled problem of seed eq. 11; the `pogo:`
// settings, with the overrides applied, choose the method and the band.
//
// Reduction (pogo.reduction_cutoff_hz; docs/structure.md, "Automatic reduction"):
//  * `auto`, and the default for a structure of more than kAutoReductionDofs DOFs: the cut-off
//    is kAutoCutoffOverFmax x fmax, with at least kAutoMinInteriorModes fixed-interface modes;
//  * a number > 0: that cut-off; 0: no reduction (above the dense solvers' 3000 DOFs an input
//    error with the memory the dense matrices would need).
// Every reduction's effect on the band roots is estimated: the analysis is repeated on a
// finer reduction (twice the cut-off, and at least m + max(m, 4) modes), and the reported
// effect (ReductionReport::effect) is twice the largest relative change of a band root. It
// bounds the reduction's error when the finer reduction's error is at most half of it.
#pragma once

#include <limits>
#include <memory>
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
  std::optional<MarginScope> margins;  ///< the roots that get margins (--margins)
};

/// The options of the analysis: the vehicle's `pogo:` settings with the overrides applied,
/// validated. Throws InputError for invalid options, and for a feed system with a measured
/// element (R(s) known only on the imaginary axis) with any method but fast.
PogoOptions resolveOptions(const model::Vehicle& vehicle, const Overrides& overrides = {});

/// The coupled problem of the vehicle (reduced as analyze(vehicle) reduces it, the automatic
/// cut-off from the vehicle's own pogo.fmax_hz). Throws
/// InputError when the vehicle has no structure or no propulsion, and as
/// coupledProblem(structure, feed) does.
CoupledProblem coupledProblem(const model::Vehicle& vehicle);

/// A structure with more DOFs than this and no `reduction_cutoff_hz` is reduced automatically.
inline constexpr Eigen::Index kAutoReductionDofs = 100;
/// The automatic cut-off, as a multiple of the band's fmax.
inline constexpr double kAutoCutoffOverFmax = 3.0;
/// The automatic reduction keeps at least this many fixed-interface modes.
inline constexpr Eigen::Index kAutoMinInteriorModes = 4;

/// The reduction used and its estimated effect on the band roots.
struct ReductionReport {
  bool reduced = false;
  bool automatic = false;           ///< cut-off chosen from the band (`auto` or the default)
  double cutoff_hz = 0.0;           ///< the cut-off of the reduction used
  Eigen::Index interior_modes = 0;  ///< its fixed-interface modes
  Eigen::Index full_dofs = 0;       ///< DOFs of the structure before the reduction
  /// The check: a finer reduction (twice the cut-off, at least m + max(m, 4) modes).
  Eigen::Index check_interior_modes = 0;
  double check_cutoff_hz = 0.0;
  /// 2 x max over the band roots s of min |s_check - s| / |s|; NaN when not estimated (the
  /// check would exceed the memory limit, or an analysis failed).
  double effect = std::numeric_limits<double>::quiet_NaN();
  [[nodiscard]] bool estimated() const { return effect == effect; }
};

/// What the analysis of a vehicle gives.
struct VehicleAnalysis {
  PogoResult result;              ///< result.options: the options used
  Eigen::Index coupled_dofs = 0;  ///< structural DOFs of the coupled problem
  bool reduced = false;           ///< the structure was Craig–Bampton reduced
  ReductionReport reduction;      ///< which reduction, and its estimated effect
  /// Each lumped line's own modes against the distributed line's, up to the band's fmax.
  std::vector<propulsion::LumpingCheck> lumping;
  /// The coupled problem that was solved (the reduction used): what a caller needs to draw
  /// the result (R(s) on the axis, the determinant), without assembling it again.
  std::shared_ptr<const CoupledProblem> problem;
};

/// resolveOptions(), the coupled problem (reduced for the resolved band), then
/// analyze(problem, options, the feed system's reach); the problem solved is kept.
VehicleAnalysis analyze(const model::Vehicle& vehicle, const Overrides& overrides = {});

}  // namespace lvstab::pogo
