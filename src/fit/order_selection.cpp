#include "lvstab/fit/order_selection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "lvstab/core/error.h"
#include "lvstab/core/numeric.h"

namespace lvstab::fit {

namespace {

/// Sorts poles into the RationalModel layout (pairs consecutive, Im > 0 first).
VectorXcd arrange(const std::vector<Complex>& units) {
  std::vector<Complex> sorted = units;
  std::sort(sorted.begin(), sorted.end(), [](const Complex& x, const Complex& y) {
    if (x.imag() != y.imag()) return x.imag() < y.imag();
    return std::abs(x.real()) < std::abs(y.real());
  });
  Eigen::Index count = 0;
  for (const Complex& a : sorted) count += a.imag() > 0.0 ? 2 : 1;
  VectorXcd poles(count);
  Eigen::Index n = 0;
  for (const Complex& a : sorted) {
    poles[n++] = a;
    if (a.imag() > 0.0) poles[n++] = std::conj(a);
  }
  return poles;
}

/// Real poles and the Im > 0 member of each pair.
std::vector<Complex> units(const VectorXcd& poles) {
  std::vector<Complex> out;
  for (Eigen::Index n = 0; n < poles.size(); ++n) {
    if (poles[n].imag() >= 0.0) out.push_back(poles[n]);
  }
  return out;
}

std::string describe(Complex a) {
  if (a.imag() == 0.0) return fmt::format("the real pole {:.6g} rad/s", a.real());
  return fmt::format("the pair {:.6g} +/- {:.6g}j rad/s ({:.6g} Hz)", a.real(), a.imag(),
                     hzFromRadPerSecond(a.imag()));
}

}  // namespace

void OrderSelectionOptions::validate() const {
  const auto fail = [](const std::string& what) {
    throw InputError("OrderSelectionOptions." + what);
  };
  if (!(target_relative_rms_error > 0.0 && target_relative_rms_error < 1.0)) {
    fail(fmt::format("target_relative_rms_error: expected a value in (0, 1), found {}",
                     target_relative_rms_error));
  }
  if (initial_order < 1) fail(fmt::format("initial_order: expected >= 1, found {}", initial_order));
  if (growth_iterations < 0) {
    fail(fmt::format("growth_iterations: expected >= 0 (0: no cap), found {}", growth_iterations));
  }
  if (max_order < initial_order) {
    fail(fmt::format("max_order: expected >= initial_order ({}), found {}", initial_order,
                     max_order));
  }
  if (fit.initial_poles.size() > 0 && fit.initial_poles.size() != initial_order) {
    fail(fmt::format("fit.initial_poles: expected initial_order = {} poles, found {}",
                     initial_order, fit.initial_poles.size()));
  }
  VectorFitOptions probe = fit;
  probe.order = initial_order;
  probe.validate();
}

OrderSelectionResult selectOrder(const FrequencyResponse& data,
                                 const OrderSelectionOptions& options) {
  data.validate();
  options.validate();
  const Eigen::Index k = data.sampleCount();
  int max_order = options.max_order;
  while (max_order > 1 && minimumSampleCount(max_order, options.fit.asymptote) > k) --max_order;
  if (minimumSampleCount(options.initial_order, options.fit.asymptote) > k) {
    throw InputError(fmt::format(
        "order selection: initial_order {} needs at least {} frequency samples, found {}",
        options.initial_order, minimumSampleCount(options.initial_order, options.fit.asymptote),
        k));
  }
  const double target = options.target_relative_rms_error;
  const VectorXd omega = data.omegaRadPerSecond();
  VectorXd sample_norm(k);
  for (Eigen::Index i = 0; i < k; ++i) sample_norm[i] = data.samples.row(i).norm();
  const double rms_norm = data.samples.norm() / std::sqrt(static_cast<double>(k));

  OrderSelectionResult out;
  const bool worst_entry = options.measure == ErrorMeasure::kWorstEntryRelativeRms;
  const auto measured = [&](const VectorFitResult& r) {
    return worst_entry ? r.summary.entry_relative_rms_error.maxCoeff()
                       : r.summary.relative_rms_error;
  };
  const auto run = [&](int order, const VectorXcd& initial, const std::string& action,
                       int max_iterations) {
    VectorFitOptions fo = options.fit;
    fo.order = order;
    fo.initial_poles = initial;
    if (max_iterations > 0) fo.max_iterations = std::min(fo.max_iterations, max_iterations);
    // The fit's own target (early stop, status) on the search's measure.
    fo.target_relative_rms_error = target;
    fo.target_measure = options.measure;
    VectorFitResult r = vectorFit(data, fo);
    OrderSelectionStep step;
    step.order = order;
    step.relative_rms_error = r.summary.relative_rms_error;
    step.measured_error = measured(r);
    step.status = r.summary.status;
    step.iterations = r.summary.iterations;
    step.action = action;
    out.steps.push_back(step);
    return r;
  };
  const auto meets = [&](const VectorFitResult& r) {
    return measured(r) <= target && r.summary.status != VectorFitStatus::kIllConditioned;
  };
  // Where to add a pair: the sample of largest error (weighted as fitted) of the worst
  // entry, or of the whole matrix.
  const auto worstSample = [&](const VectorFitResult& r) {
    const MatrixXcd diff = evaluateAtSamples(r.model, data.s) - data.samples;
    Eigen::Index entry = 0;
    if (worst_entry) r.summary.entry_relative_rms_error.maxCoeff(&entry);
    const bool relative = options.fit.weighting == Weighting::kInverseMagnitude;
    Eigen::Index worst = 0;
    double worst_value = -1.0;
    for (Eigen::Index i = 0; i < k; ++i) {
      double value = 0.0;
      if (worst_entry) {
        const double scale = std::abs(data.samples(i, entry));
        value = std::abs(diff(i, entry)) / (relative && scale > 0.0 ? scale : 1.0);
      } else {
        value = diff.row(i).norm() / (relative && sample_norm[i] > 0.0 ? sample_norm[i] : 1.0);
      }
      if (value > worst_value) {
        worst_value = value;
        worst = i;
      }
    }
    return worst;
  };

  // Growth. With growth_iterations the fits on the way are capped (their poles only seed
  // the next order); the one that meets the target, or the last, is then run to convergence.
  const int cap = options.growth_iterations;
  VectorFitResult current =
      run(options.initial_order, options.fit.initial_poles,
          options.fit.initial_poles.size() > 0 ? "given initial poles" : "initial poles", cap);
  int order = options.initial_order;
  const auto finish = [&]() {
    if (cap > 0 && current.summary.status == VectorFitStatus::kMaxIterations &&
        current.summary.iterations >= cap) {
      const VectorFitResult continued =
          run(order, current.model.poles, "continued to convergence", 0);
      // Relocation does not lower the error monotonically: a capped fit that meets the target
      // is kept when continuing it loses the target.
      if (meets(continued) || !meets(current)) current = continued;
    }
  };
  if (meets(current) || order + 2 > max_order) finish();
  VectorFitResult best = current;
  while (!meets(current) && order + 2 <= max_order) {
    const Eigen::Index worst = worstSample(current);
    double beta = omega[worst];
    if (!(beta > 0.0)) beta = k > 1 ? omega[1] : 1.0;
    std::vector<Complex> u = units(current.model.poles);
    u.emplace_back(-options.fit.initial_damping * beta, beta);
    order += 2;
    current = run(
        order, arrange(u),
        fmt::format("added a pair at {:.6g} Hz (largest error)", hzFromRadPerSecond(beta)), cap);
    if (meets(current) || order + 2 > max_order) finish();
    if (measured(current) < measured(best)) best = current;
  }

  if (!meets(current)) {
    out.fit = measured(best) < measured(current) ? best : current;
    out.order = static_cast<int>(out.fit.model.order());
    out.target_reached = false;
    if (out.fit.summary.status == VectorFitStatus::kConverged) {
      out.fit.summary.status = VectorFitStatus::kToleranceNotReached;
      out.fit.summary.message +=
          fmt::format("; the {} {:.3e} is above the target {:.1e}",
                      worst_entry ? "worst entry's relative RMS error" : "relative RMS error",
                      measured(out.fit), target);
    }
    out.reason = fmt::format(
        "target {:.1e} not reached up to order {} (max_order {}{}); the best fit, order {}, has "
        "a {} of {:.3e}",
        target, order, options.max_order,
        max_order < options.max_order ? fmt::format(", {} allowed by the samples", max_order) : "",
        out.order, worst_entry ? "worst-entry relative RMS error" : "relative RMS error",
        measured(out.fit));
    return out;
  }

  // Pruning.
  std::string failed_smaller;
  if (options.prune) {
    while (current.model.order() > 1) {
      const std::vector<Complex> u = units(current.model.poles);
      if (u.size() < 2) break;
      // Significance of each unit: the peak of its term relative to the RMS of ||H||.
      std::size_t least = 0;
      double least_value = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < u.size(); ++i) {
        Eigen::Index n = 0;
        while (current.model.poles[n] != u[i]) ++n;
        const double peak =
            current.model.residues[static_cast<std::size_t>(n)].cwiseAbs().maxCoeff() /
            std::max(std::abs(u[i].real()), 1e-300);
        if (peak < least_value) {
          least_value = peak;
          least = i;
        }
      }
      std::vector<Complex> smaller = u;
      smaller.erase(smaller.begin() + static_cast<std::ptrdiff_t>(least));
      const VectorXcd poles = arrange(smaller);
      const int smaller_order = static_cast<int>(poles.size());
      const VectorFitResult trial =
          run(smaller_order, poles,
              fmt::format("removed {} (least significant, peak {:.2e} of the RMS response)",
                          describe(u[least]), least_value / rms_norm),
              0);
      if (!meets(trial)) {
        failed_smaller = fmt::format("order {} (without {}) gave {:.3e}", smaller_order,
                                     describe(u[least]), measured(trial));
        break;
      }
      current = trial;
    }
  }
  out.fit = current;
  out.order = static_cast<int>(current.model.order());
  out.target_reached = true;
  out.reason = fmt::format(
      "order {} meets the target {:.1e} ({} {:.3e}){}", out.order, target,
      worst_entry ? "worst-entry relative RMS error" : "relative RMS error", measured(current),
      failed_smaller.empty()
          ? (out.order == options.initial_order ? std::string("; it is the initial order")
                                                : std::string())
          : "; the next smaller model, " + failed_smaller + ", does not");
  return out;
}

std::string OrderSelectionResult::briefReport() const {
  return fmt::format("order selection: order {}, relative RMS error {:.3e}, target {}", order,
                     fit.summary.relative_rms_error, target_reached ? "reached" : "NOT reached");
}

std::string OrderSelectionResult::fullReport() const {
  std::ostringstream o;
  o << briefReport() << "\n  " << reason << "\n";
  for (const OrderSelectionStep& s : steps) {
    o << fmt::format(
        "  order {:3d}: relative RMS error {:.3e} (measured {:.3e}), {} ({} "
        "iterations): {}\n",
        s.order, s.relative_rms_error, s.measured_error, toString(s.status), s.iterations,
        s.action);
  }
  return o.str();
}

}  // namespace lvstab::fit
