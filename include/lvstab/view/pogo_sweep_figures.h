// The POGO sweep of a report (pogo/sweep.h): frequency and damping ratio of every tracked mode
// against flight time (one trace per mode, named as the sweep names it), the stability boundary
// zeta = 0, the coalescence points and the first growth marked, and the margins g*, phi*, c* per
// mode against time; the tables of the modes and of the coalescence events. Per-mode margins at
// one time (PogoResult::margins): pogoMarginFigure / pogoMarginTable.
#pragma once

#include <optional>
#include <vector>

#include "lvstab/pogo/analysis.h"
#include "lvstab/pogo/sweep.h"
#include "lvstab/view/report.h"

namespace lvstab::view {

/// The modes drawn: those with at least one point in the band, and those that grow at some
/// time wherever they are (every point of such a mode is drawn, in and out of the band), in
/// the sweep's order.
std::vector<const pogo::TrackedMode*> drawnModes(const pogo::SweepResult& sweep);

/// "pogo-sweep-frequency", "pogo-sweep-damping" and, when a margin was found at some time,
/// "pogo-sweep-margins".
std::vector<Figure> pogoSweepFigures(const pogo::SweepResult& sweep);

/// The tracked modes (summary per mode with the least margins and when), and the coalescence
/// events.
std::vector<Table> pogoSweepTables(const pogo::SweepResult& sweep);

/// The verdict of the sweep in words (first growth or stable at every time, worst status).
std::string pogoSweepText(const pogo::SweepResult& sweep);

/// g*, phi* (deg) and c* of every root that has margins, against its frequency
/// ("pogo-margins"); nullopt when no root has margins.
std::optional<Figure> pogoMarginFigure(const pogo::PogoResult& result);
/// The same as a table (with the neutral frequencies and why a margin is missing).
Table pogoMarginTable(const pogo::PogoResult& result);

}  // namespace lvstab::view
