// lvstab core — golden-section search for a minimum on a bracket (shared by the flight loop's
// margin refinement and the flight sensitivities' bending peaks).
#pragma once

#include <cmath>
#include <utility>

namespace lvstab {

/// The best point found by goldenSectionMinimum: x and f(x).
struct GoldenSectionResult {
  double x = 0.0;
  double value = 0.0;
};

/// Golden-section search for a minimum of f on [a, b] (f unimodal there): at most
/// `max_iterations` steps, stopped as soon as `narrow_enough(a, b)` holds for the current
/// bracket. Returns the better of the two interior points.
template <class F, class Narrow>
GoldenSectionResult goldenSectionMinimum(F&& f, double a, double b, int max_iterations,
                                         Narrow&& narrow_enough) {
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = b - phi * (b - a), x2 = a + phi * (b - a);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < max_iterations && !narrow_enough(a, b); ++it) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - phi * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + phi * (b - a);
      f2 = f(x2);
    }
  }
  return f1 < f2 ? GoldenSectionResult{x1, f1} : GoldenSectionResult{x2, f2};
}

}  // namespace lvstab
