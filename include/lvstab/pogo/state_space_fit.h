// lvstab pogo — R(s) of a lumped propulsion network in the fast method's pole-residue form
// (seed 000, eq. 13) from its state space, in place of a fit (issue 11).
//
// A lumped network (no distributed line, chamber delay or measured element) has the state space
//   R(s) = C (sI - A)^-1 B + D + s D1          (propulsion/state_space.h),
// so with the balanced A_b = T^-1 A T = V Lambda V^-1 (T diagonal, Parlett–Reinsch):
//   R(s) = s D1 + D + sum_k (C T v_k)(w_k^T T^-1 B) / (s - lambda_k),  w_k^T the rows of V^-1
// (a solve with V, no inverse): M_pq = D1, D_pq = D, the poles of R the eigenvalues of A, each
// with a rank-1 residue. This is R itself, not an approximation of it: the fast method's
// augmentation (fast_method.h, steps 2-4) then gives the roots of det T to the accuracy of
// the eigenvectors.
//
// Why (docs/pogo.md, fast, "On a general lumped network"): a fit on the imaginary axis cannot
// resolve poles of R closer together than their distance to the axis allows
// (core_two_boosters.yaml: a double pole and a third 0.0086 rad/s from it, 202 rad/s left of
// the axis, fitted as one pole), nor place heavily damped poles to 1e-6 with too few poles
// (the automatic order stopped at its cap, 40, with 46 eigenvalues of A below 90 Hz): the band
// roots next to them were up to 1.5e-4 off the exact ones and the fit placed a pole R does not
// have; from the state space they agree to 2e-12.
//
// The form is checked against the network's own frequency-domain R(s) (Network::
// velocityImpedance, a route independent of the state space) on the imaginary axis over the
// fitted band and on a line inside the band region; it is not used when the two differ by
// more than kStateSpaceFitAgreement (e.g. a defective A, whose eigenvectors do not span).
#pragma once

#include <memory>
#include <string>

#include "lvstab/core/eigen_types.h"
#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/fast_method.h"
#include "lvstab/pogo/root.h"
#include "lvstab/propulsion/network.h"

namespace lvstab::pogo {

/// The largest relative difference ||R_ss(s) - R(s)||_F / ||R(s)||_F at the check points for
/// which the state-space form is used.
inline constexpr double kStateSpaceFitAgreement = 1e-6;

/// R(s) in the eq. 13 form from the state space, and how well it matched R at the checks.
struct StateSpaceFit {
  ImpedanceFit fit;         ///< poles and rank-1 residues (rank 0: negligible, as the fit)
  Eigen::Index states = 0;  ///< of the state space (the number of poles)
  double error = 0.0;       ///< max over the check points of the relative difference
  int check_points = 0;     ///< where R_ss was compared with the network's R(s)
  double seconds = 0.0;     ///< to build and check it (the fast method's fit time)
};

/// The state-space form, or none (`message` says why): the network is not lumped, its state
/// space is unsupported, or the form differs from R(s) by more than kStateSpaceFitAgreement.
struct StateSpaceFitResult {
  std::shared_ptr<const StateSpaceFit> fit;
  std::string message;
};

/// The form for `network`, checked over the band's fitted range (fitBand of FastOptions:
/// fmin / 2 to 1.5 fmax) and inside its region. rank_tolerance as FastOptions::rank_tolerance.
StateSpaceFitResult stateSpaceFit(const propulsion::Network& network, const Band& band,
                                  double rank_tolerance);

/// What pogo::analyze(vehicle) does (model/pogo_analysis.h): sets options.fast.state_space
/// for a general network (not the single-system shorthand, which keeps seed 000's fit and its
/// comparison with the seed's Table 1) that is lumped, when the fit order is automatic
/// (an explicit fit_order asks for the fit). Returns why not, empty when set.
std::string useStateSpaceFit(const propulsion::Network& network, PogoOptions& options);

}  // namespace lvstab::pogo
