// The POGO figures of a report: the paper's Figs. 2–3 (every entry of R(jω), exact against
// the fitted model, with the fit's error) and Figs. 4–5 (|det T(s)|^-1 over the band region
// of the s-plane with the roots, the poles of R and the counting contour), and the root map.
#pragma once

#include <string>
#include <vector>

#include "lvstab/pogo/analysis.h"
#include "lvstab/view/report.h"

namespace lvstab::view {

struct PogoFigureOptions {
  int response_points = 300;  ///< log-spaced frequencies over the band for R(jω)
  int map_points_re =
      90;  ///< grid of the det T map along Re s (a third coarse, the rest near the axis)
  int map_points_im = 300;  ///< ... along Im s
  void validate() const;
};

/// Figures of one analysis (method exact: fast fit + refined roots + completeness region;
/// with method fast or direct, the figures that need the missing parts are left out).
std::vector<Figure> pogoFigures(const pogo::CoupledProblem& problem, const pogo::PogoResult& result,
                                const PogoFigureOptions& options = {});

}  // namespace lvstab::view
