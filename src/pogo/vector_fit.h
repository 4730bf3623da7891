// lvstab pogo — internal relaxed vector fitting with common poles (Gustavsen 2006).
//
// A small, self-contained stand-in used by the fast POGO method until the fit module
// (issue 4) provides its own; it fits a matrix-valued H(s) sampled on the imaginary axis
// with H(s) ~ sum_n C_n/(s - a_n) + D (poles real or in conjugate pairs, stable).
#pragma once

#include <functional>
#include <string>

#include "lvstab/core/eigen_types.h"
#include "lvstab/fit/rational_model.h"

namespace lvstab::pogo::detail {

struct VectorFitOptions {
  int order = 0;                  ///< > 0: fixed order; 0: smallest order meeting tolerance
  int max_order = 40;             ///< cap of the automatic order search
  double tolerance = 1e-8;        ///< target worst per-entry relative RMS error
  int max_iterations = 30;        ///< pole-relocation iterations per order
  double pole_tolerance = 1e-12;  ///< relative pole change that ends the relocation
};

struct VectorFitResult {
  fit::RationalModel model;       ///< poles in rad/s
  double relative_rms_error = 0;  ///< worst over entries of ||H - fit|| / ||H||
  int iterations = 0;             ///< relocation iterations at the chosen order
  int orders_tried = 0;
  bool converged = false;  ///< error <= tolerance
};

/// Samples: omega_rad_s (n), values H(j omega) (one rows x cols matrix per sample).
VectorFitResult vectorFit(const VectorXd& omega_rad_s, const std::vector<MatrixXcd>& samples,
                          const VectorFitOptions& options);

/// H(s) of a rational model (independent of the fit module's implementation).
MatrixXcd evaluateRational(const fit::RationalModel& model, Complex s);

}  // namespace lvstab::pogo::detail
