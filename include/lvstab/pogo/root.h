// lvstab pogo — a root of det T(s) (seed 000, eq. 12) with what lvstab knows about it.
#pragma once

#include <string>
#include <vector>

#include "lvstab/core/eigen_types.h"
#include "lvstab/core/status.h"

namespace lvstab::pogo {

/// The analysis band and the region of the s-plane that decides POGO stability:
/// Im s in [2 pi fmin, 2 pi fmax], Re s in [-decay_limit, +decay_limit] (rad/s).
struct Band {
  double fmin_hz = 1.0;
  double fmax_hz = 60.0;
  double decay_limit_rad_s = 0.0;  ///< <= 0: 2 pi fmax
  /// |s| below 2 pi x this: near-zero candidates the exact method does not refine.
  double rigid_body_hz = 0.05;
  /// A root is the rigid-body motion (s = 0) only when |s| < near_zero_relative x 2 pi fmax;
  /// beyond it a near-zero root is an ordinary (real or complex) root, growing if Re s > 0.
  double near_zero_relative = 1e-6;

  [[nodiscard]] double omegaMin() const;
  [[nodiscard]] double omegaMax() const;
  [[nodiscard]] double decayLimit() const;
  /// near_zero_relative x 2 pi fmax, rad/s.
  [[nodiscard]] double nearZeroRadius() const { return near_zero_relative * omegaMax(); }
  /// Throws InputError naming the option.
  void validate() const;
};

enum class RootKind {
  kBand,         ///< complex root inside the band region: decides stability
  kOutsideBand,  ///< complex root with a frequency outside the band (or beyond the decay limit)
  kReal,         ///< real root (non-oscillatory: feed-line / rigid-body dynamics)
  kRigidBody,    ///< |s| < Band::nearZeroRadius(): the free–free rigid-body motion (s = 0)
};

/// What dominates the mode, from the eigenvector x of T(s) x = 0: the share of the modal
/// apparent mass carried by the structure, |x^H M x| / (|x^H M x| + |x^H L_sp R(s)/s L_qs x|).
struct Root {
  Complex s;  ///< rad/s
  /// Backward error ||T(s) v|| / (|s|^2 ||M|| + |s| ||C|| + ||K|| + |s| ||L_sp R L_qs||) of
  /// the eigenpair (s, v), ||v|| = 1, v the null vector of T(s) by inverse iteration, in the
  /// scaled form (Frobenius norms); >= sigma_min(T(s)) / (...), and sigma_min itself when
  /// that is above 1e-8.
  double residual = 0.0;
  double further_change = 0.0;  ///< |s change| / |s| of one more Newton step (exact only)
  bool converged = true;
  RootKind kind = RootKind::kBand;
  double structure_share = 1.0;  ///< see above; < 0.5: propulsion-dominated
  int iterations = 0;
  /// Identity by continuation (pogo/margins.h: the coupling scaled from 1 to 0): "structure
  /// mode k" or "feed mode j" with the frequency and damping it starts from; "" when not
  /// followed (roots outside the band, method direct, or the continuation was lost).
  std::string origin;
  bool feed_origin = false;    ///< origin is a pole of R (a propulsion-only mode)
  Complex origin_s{0.0, 0.0};  ///< the uncoupled root it continues from (rad/s)
  /// The null vector x of T(s) (physical DOFs, x = D v of the residual's inverse iteration),
  /// when the exact method computed it; empty otherwise.
  VectorXcd mode_shape;

  [[nodiscard]] double frequencyHz() const;
  [[nodiscard]] double dampingRatio() const;  ///< -Re s / |s|
  [[nodiscard]] bool stable() const { return s.real() <= 0.0; }
  /// Re s > 0 and not the rigid-body motion: a growing root, wherever it is.
  [[nodiscard]] bool growing() const { return s.real() > 0.0 && kind != RootKind::kRigidBody; }
  [[nodiscard]] const char* dominatedBy() const {
    return structure_share >= 0.5 ? "structure" : "propulsion";
  }
};

const char* toString(RootKind kind);

}  // namespace lvstab::pogo
