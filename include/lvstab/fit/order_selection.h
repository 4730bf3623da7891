// lvstab — choosing the order of a vector fit for a target relative RMS error.
//
// The search (docs/fit.md, "Order selection"), every fit warm-started from the poles of an
// earlier one:
//  * Growth: from initial_order, a pair a = -d beta +/- j beta (d = fit.initial_damping) at
//    each significant peak of the current fit's error (>= 10 % of the largest; of the worst
//    entry for ErrorMeasure::kWorstEntryRelativeRms), at most doubling the pairs per step,
//    until the target is met or max_order is reached.
//  * Noise floor: when the misfit is white (lag-1 correlation over frequency < 0.3, like
//    noise rather than a missing resonance) only one pair is added; if that does not lower
//    the error by 10 %, the error no longer improves with order: the search stops, and
//    reports the smallest order whose error is within 10 % of the best (noise_floor).
//  * Bisection between the largest order known to miss the target (or the floor) and the
//    smallest known to meet it, each trial starting from the larger fit's poles without its
//    least significant ones (peak of the term, max_e |C_n,e| / |Re a_n|).
//  * Pruning: removes the least significant pole (a real pole or a pair) and refits, as long
//    as the smaller model still meets the target.
// The result states the chosen order and why (which smaller order failed, that max_order was
// hit, or the noise floor).
//
//   fit::OrderSelectionOptions options;
//   options.target_relative_rms_error = 1e-4;
//   fit::OrderSelectionResult chosen = fit::selectOrder(data, options);
//   std::cout << chosen.reason << "\n";
#pragma once

#include <string>
#include <vector>

#include "lvstab/core/status.h"
#include "lvstab/fit/frequency_response.h"
#include "lvstab/fit/vector_fit.h"

namespace lvstab::fit {

struct OrderSelectionOptions {
  /// Target of `measure`. In (0, 1).
  double target_relative_rms_error = 1e-3;
  ErrorMeasure measure = ErrorMeasure::kRelativeRms;
  /// First order tried (>= 1) and the largest allowed (>= initial_order). The largest is
  /// also limited by the sample count (minimumSampleCount).
  int initial_order = 2;
  int max_order = 60;
  /// Try to remove poles once the target is met. false also grows one pair per step (the
  /// search cannot come back down from an overshoot), as the POGO fast method wants.
  bool prune = true;
  /// > 0: the fits of the search (growth, bisection and pruning trials) stop after at most
  /// this many iterations (a missed target is then final for that order; the poles of a
  /// growth fit only start the next order); the chosen fit is continued from its poles to
  /// convergence. 0: every fit runs to its own convergence (max_iterations), as a fit far
  /// from the target may oscillate for all of them, up to 10x slower.
  int growth_iterations = 3;
  /// > 0 (with growth_iterations > 0): the search starts from given `fit.initial_poles` of an
  /// earlier converged fit of a nearby response (a sweep's previous time, a dispersion's
  /// nominal). The first fit relocates them at most this many times (instead of
  /// growth_iterations); when it meets the target it is the chosen fit as it is (not
  /// continued to convergence: its error is measured like any other); otherwise the search
  /// goes on from it as usual. 0: the first fit is a growth fit like the others.
  int given_poles_iterations = 0;
  /// With given poles (given_poles_iterations > 0): first their residues alone, no
  /// relocation; when that meets the target it is the chosen fit (a sweep's time whose R did
  /// not move since the last). Costs one residue pass when it does not: a sweep sets it only
  /// while it keeps succeeding (pogo/sweep.h).
  bool given_poles_residues_first = false;
  /// Options of every fit (asymptote, weighting, tolerances, ...). `order` and
  /// `target_relative_rms_error` are set by the search. `initial_poles`, when given, start
  /// the first fit (exactly initial_order of them, e.g. the poles of an earlier fit); the
  /// later fits start from the poles the search found.
  VectorFitOptions fit;

  /// Throws InputError naming the option, expected and found.
  void validate() const;
};

/// One fit tried by the search.
struct OrderSelectionStep {
  int order = 0;
  double relative_rms_error = 0.0;
  double measured_error = 0.0;  ///< the error of OrderSelectionOptions::measure
  VectorFitStatus status = VectorFitStatus::kMaxIterations;
  int iterations = 0;
  double seconds = 0.0;  ///< wall time of the fit
  std::string action;    ///< "initial", "added a pair at 12.3 Hz", "removed the pole ..."
};

struct OrderSelectionResult {
  VectorFitResult fit;  ///< the chosen fit
  int order = 0;
  bool target_reached = false;
  /// The error stopped improving with order (noisy data): the search stopped there.
  /// noise_floor_order is the smallest order at the floor (the chosen one), its error
  /// noise_floor_error.
  bool noise_floor = false;
  int noise_floor_order = 0;
  double noise_floor_error = 0.0;
  std::string reason;  ///< why this order, in words
  std::vector<OrderSelectionStep> steps;

  /// The chosen fit's status; a target that was not reached (noise floor included) is
  /// "target not met".
  [[nodiscard]] Status outcome() const;
  /// One line: chosen order, error, target.
  [[nodiscard]] std::string briefReport() const;
  /// The brief report, the reason and every step.
  [[nodiscard]] std::string fullReport() const;
};

/// Searches the smallest order meeting the target (see the file comment). The chosen
/// fit's status is kToleranceNotReached when no order up to max_order met the target
/// (and its iteration converged).
/// Throws InputError for invalid options or data (as vectorFit).
OrderSelectionResult selectOrder(const FrequencyResponse& data,
                                 const OrderSelectionOptions& options);

}  // namespace lvstab::fit
