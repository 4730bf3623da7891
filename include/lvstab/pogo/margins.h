// How far a POGO root is from instability. For a root s of det T(s) = 0,
//   T(s; g, phi, c) = s^2 M + c s C + K - g e^{j phi} s L_sp R(s) L_qs,
// the gain margin is the factor g on the propulsion coupling (phi = 0, c = 1) at which that
// root reaches the imaginary axis; the phase margin the rotation phi (g = 1, c = 1); the
// critical damping factor the scale c of the structural damping (g = 1, phi = 0). g < 1 (or
// c > 1) for a growing root. Each is found by Newton on Re s(p) = 0 from the root, with
// ds/dp = -(u^H T_p v) / (u^H T'(s) v) from the left and right null vectors of the exact T,
// and s(p) refined by Newton on det T at every step — no scanning. The walk: continuation in
// u = ln g, u = ln c or u = phi from the nominal value (adaptive steps, the null-vector
// predictor, a corrector that must stay near the prediction) until Re s changes sign, then
// a Newton iteration on Re s(u) = 0 kept inside that bracket (bisection otherwise). The gain
// is walked in its destabilizing direction (up for a stable root, down for a growing one),
// the damping factor likewise (down / up), the phase both ways (the smaller |phi| wins). A
// walk that covers the whole range ([1e-4, 1e4] or (-pi, pi]) without a sign change is an
// answer (Margin::beyond_limit: no crossing), not a failure. R'(s) is one central
// difference (pogo::CoupledProblem::impedanceDerivativeCentral): 3 evaluations of R per
// Newton iteration, the sensitivity from the last iteration's matrices.
#pragma once

#include <optional>
#include <string>

#include <vector>

#include "lvstab/pogo/coupled_problem.h"
#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

enum class MarginParameter { kGain, kPhase, kDamping };
const char* toString(MarginParameter parameter);

struct MarginOptions {
  /// Cap on the steps of one margin: continuation steps in the parameter and Newton /
  /// bisection steps on Re s(p) = 0 together (each step: one refinement of the root).
  int max_steps = 60;
  int max_root_iterations = 15;     ///< Newton iterations on det T at each step
  double tolerance = 1e-12;         ///< |Re s| <= tolerance |s| at the neutral point
  double max_gain = 1e4;            ///< beyond: no gain margin (the root does not cross)
  double max_damping_factor = 1e4;  ///< beyond: no critical damping
  /// Multiplicity m of the root as a zero of det T (identical branches on identical nodes
  /// give multiple roots that stay multiple as g, phi or c change, exact_method.h): Newton
  /// steps are m / (f'/f) (Schroeder's step, quadratic there; the plain step converges only
  /// linearly and the walk loses the root).
  int multiplicity = 1;
  void validate() const;
};

struct Margin {
  MarginParameter parameter = MarginParameter::kGain;
  bool found = false;
  double value = 0.0;                 ///< g, phi (rad, in (-pi, pi]) or c at the neutral point
  double neutral_frequency_hz = 0.0;  ///< Im s / 2 pi there
  int steps = 0;
  /// Not found because there is none: the walk covered the whole range (g or c to 1 / max or
  /// max in its direction, phi over (-pi, pi]) and Re s kept its sign (message says so).
  bool beyond_limit = false;
  std::string message;  ///< why none was found
};

struct RootMargins {
  Margin gain, phase, damping;
};

/// The three margins of one root (s: a converged root of the problem, Im s > 0).
RootMargins rootMargins(const CoupledProblem& problem, Complex s, double omega_ref,
                        const MarginOptions& options = {});

/// One margin.
Margin rootMargin(const CoupledProblem& problem, Complex s, double omega_ref,
                  MarginParameter parameter, const MarginOptions& options = {});

/// The same, the walk on `guide` — a cheap model of the same problem, e.g.
/// pogo::fittedProblem(problem, fast.fit) (fast_method.h), R(s) to the fit's accuracy and R'
/// analytic — and the neutral point then solved on `problem` itself: Newton on Re s(u) = 0
/// with the exact T's root and ds/du, from the guide's neutral point (a few refinements on
/// the exact R instead of the whole walk). A guide whose walk finds no crossing gives that
/// answer (the whole range walked, or the root lost on the way, e.g. a multiple root: the
/// message says it was walked on the fit); when the exact Newton does not converge to the
/// guide's neutral root, the margin is walked on `problem` as above.
Margin rootMargin(const CoupledProblem& problem, const CoupledProblem& guide, Complex s,
                  double omega_ref, MarginParameter parameter, const MarginOptions& options = {});
RootMargins rootMargins(const CoupledProblem& problem, const CoupledProblem& guide, Complex s,
                        double omega_ref, const MarginOptions& options = {});

}  // namespace lvstab::pogo
