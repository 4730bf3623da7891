// lvstab flight (internal) — the frozen-time loop analysis of given state spaces, shared by
// the coupled form (coupled_analysis.cpp): the same stages as analyze(FrozenPlane) (poles,
// Nyquist count, frequency response, crossings grouped by kind, margins, flexible modes,
// requirements) on a loop the caller assembled.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "lvstab/flight/equations.h"
#include "lvstab/flight/loop_analysis.h"

namespace lvstab::flight::detail {

/// A flexible mode whose band groups the crossings (slosh or bending).
struct ModeBand {
  std::string name;
  bool slosh = false;
  double omega_rad_s = 0;
};

struct LoopSystems {
  double time_s = 0;
  Plane plane = Plane::kPitch;
  StateSpace air;            ///< the open-loop vehicle (poles only)
  StateSpace loop0;          ///< broken loop, delay applied outside (e^{-s delay_s})
  StateSpace loopP;          ///< broken loop, delay as Pade states
  Eigen::MatrixXd closed_a;  ///< the closed loop (Pade delay)
  std::vector<std::string> closed_states;
  double delay_s = 0;
  double top_model_omega_rad_s = 0;  ///< highest model frequency (default omega_max)
  std::vector<ModeBand> bands;
};

/// The analysis of the loop `sys` (tail-wags-dog and trim left unset).
LoopAnalysis analyzeLoopSystems(const LoopSystems& sys, const AnalysisOptions& options,
                                AnalysisWorkspace& workspace);

/// The default top frequency of the analysis for a model whose highest frequency is given.
double defaultOmegaMax(double top_model_omega_rad_s, const AnalysisOptions& options);

}  // namespace lvstab::flight::detail
