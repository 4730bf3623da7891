// lvstab — choosing the order of a vector fit for a target relative RMS error.
//
// Starting from initial_order, the search grows the model by one complex pair at a time,
// placed at the frequency where the current fit's error is largest (of the worst entry
// for ErrorMeasure::kWorstEntryRelativeRms) (a = -d beta +/- j beta,
// d = fit.initial_damping), refitting from the converged poles plus the new pair, until
// the relative RMS error meets the target or max_order is reached. Then it prunes: it
// removes the least significant pole (a real pole or a pair, by the peak of its term,
// max_e |C_n,e| / |Re a_n|, relative to the RMS of ||H(s_k)||_F) and refits from the
// remaining poles, as long as the smaller model still meets the target. The result
// states the chosen order and why (which smaller order failed, or that max_order was hit).
//
//   fit::OrderSelectionOptions options;
//   options.target_relative_rms_error = 1e-4;
//   fit::OrderSelectionResult chosen = fit::selectOrder(data, options);
//   std::cout << chosen.reason << "\n";
#pragma once

#include <string>
#include <vector>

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
  /// Try to remove poles once the target is met.
  bool prune = true;
  /// > 0: the fits of the growth stop after at most this many iterations (their poles only
  /// start the next order); the fit that meets the target, or the last one, is continued
  /// from its poles to convergence. 0: every fit runs to its own convergence.
  int growth_iterations = 0;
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
  std::string action;  ///< "initial", "added a pair at 12.3 Hz", "removed the pole ..."
};

struct OrderSelectionResult {
  VectorFitResult fit;  ///< the chosen fit
  int order = 0;
  bool target_reached = false;
  std::string reason;  ///< why this order, in words
  std::vector<OrderSelectionStep> steps;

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
