// lvstab pogo — the direct method (see direct_method.h).
#include "lvstab/pogo/direct_method.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"
#include "newton.h"
#include "root_internal.h"

namespace lvstab::pogo {

void DirectOptions::validate() const {
  if (!(grid_spacing_hz > 0.0 && std::isfinite(grid_spacing_hz))) {
    throw InputError(
        fmt::format("pogo option direct_grid_hz: expected a positive spacing in Hz, found {}",
                    grid_spacing_hz));
  }
  if (damping_ratios.empty()) {
    throw InputError("pogo option direct_damping_ratios: expected at least one damping ratio");
  }
  for (double z : damping_ratios) {
    if (!(z >= 0.0 && z < 1.0)) {
      throw InputError(
          fmt::format("pogo option direct_damping_ratios: expected values in [0, 1), found {}", z));
    }
  }
  if (max_iterations < 1 || max_iterations > 1000) {
    throw InputError(
        fmt::format("pogo option direct_max_iterations: expected an integer in [1, 1000], found {}",
                    max_iterations));
  }
  if (max_starts < 1 || max_starts > 10000000) {
    throw InputError(
        fmt::format("pogo option direct_max_starts: expected an integer in [1, 10000000], found {}",
                    max_starts));
  }
  if (!(tolerance >= 1e-15 && tolerance <= 1e-3)) {
    throw InputError(fmt::format(
        "pogo option direct_tolerance: expected a relative step in [1e-15, 1e-3], found {}",
        tolerance));
  }
}

DirectResult solveDirect(const CoupledProblem& problem, const Band& band,
                         const DirectOptions& options) {
  band.validate();
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  DirectResult out;
  const double omega_ref = band.omegaMax();
  // Columns of the grid: every grid_spacing_hz, fewer when that needs more than max_starts.
  const double rows = static_cast<double>(options.damping_ratios.size());
  const double wanted =
      std::max(1.0, std::floor((band.fmax_hz - band.fmin_hz) / options.grid_spacing_hz));
  const double allowed = std::max(1.0, std::floor(options.max_starts / rows) - 1.0);
  const int nf = static_cast<int>(std::min(wanted, allowed));
  out.requested_starts = static_cast<int>(std::min((wanted + 1.0) * rows, 2e9));
  out.capped = wanted > allowed;
  out.spacing_hz = (band.fmax_hz - band.fmin_hz) / nf;
  std::vector<Complex> found;
  for (int i = 0; i <= nf; ++i) {
    const double w = band.omegaMin() + (band.omegaMax() - band.omegaMin()) * i / nf;
    for (double zeta : options.damping_ratios) {
      const Complex s0(-zeta * w, w * std::sqrt(1.0 - zeta * zeta));
      ++out.starts;
      const detail::NewtonResult r =
          detail::newtonOnDeterminant(problem, s0, omega_ref, found, options.max_iterations,
                                      options.tolerance, 0.2 * omega_ref);
      out.evaluations += r.iterations + 1;
      if (!r.converged) continue;
      ++out.converged_starts;
      const Complex root_s = r.s.imag() < 0.0 ? std::conj(r.s) : r.s;  // T(conj s) = conj T(s)
      if (classify(root_s, band) != RootKind::kBand) continue;
      const bool dup = std::any_of(found.begin(), found.end(), [&](Complex d) {
        return std::abs(d - root_s) <= 1e-7 * std::abs(root_s);
      });
      if (dup) continue;
      const detail::ResidualResult res = detail::residualAt(problem, root_s, omega_ref);
      if (!(res.relative <= 1e-8)) continue;  // a false convergence
      found.push_back(root_s);
      found.push_back(std::conj(root_s));
      Root root;
      root.s = root_s;
      root.iterations = r.iterations;
      root.further_change = r.further_change;
      root.residual = res.relative;
      root.structure_share = res.structure_share;
      root.kind = RootKind::kBand;
      out.roots.push_back(root);
    }
  }
  sortRoots(out.roots);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace lvstab::pogo
