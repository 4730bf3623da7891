// The self-contained HTML page of a report: the plotting library (plotly.js, inlined at
// build time from the pinned npm package; its licence in the page), the report's data as
// JSON, and a few lines of script that draw each figure from that data. No network access:
// the page forbids every request with its Content-Security-Policy.
#pragma once

#include <string>

#include "lvstab/view/report.h"

namespace lvstab::view {

/// Name and version of the inlined plotting library ("plotly.js-cartesian-dist-min 4.1.1").
std::string plottingLibrary();

/// The whole page.
std::string renderHtml(const Report& report);

}  // namespace lvstab::view
