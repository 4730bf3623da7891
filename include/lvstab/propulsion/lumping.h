// lvstab — is a lumped line fine enough? Its own modes against the distributed line's.
//
// A `line` of n L-sections (series inertance, then compliance) is a first-order
// approximation of the distributed line, one of n pi-sections (half the compliance on either
// side of the inertance, `section: pi`) a second-order one (docs/propulsion.md). Its "own modes"
// are those of the line alone, lossless, between a constant-pressure end and a closed end, taken
// both ways round (inlet p = 0 and outlet q = 0: T22(j omega) = 0; inlet q = 0 and outlet p = 0:
// T11(j omega) = 0); the distributed line has f_k = (2k - 1) a / (4 l) for both. Every mode
// with f_k <= fmax is compared; the worst relative difference decides.
#pragma once

#include <vector>

#include <string>

#include "lvstab/propulsion/feed_system.h"
#include "lvstab/propulsion/network.h"

namespace lvstab::propulsion {

/// Tolerance on the line's own modes (relative frequency difference), issue 10.
inline constexpr double kLumpingTolerance = 0.01;

struct LumpingCheck {
  std::size_t index = 0;  ///< index of the line in its chain (segment)
  /// Where the line is, as in the model file below `propulsion.`: "feedline[3]" (the
  /// shorthand), "systems[1].feedline[0].branches[2].feedline[1]" (a network).
  std::string element;
  int segments = 1;                    ///< its segment count
  double segments_per_wavelength = 0;  ///< n a / (l fmax): wavelength a/fmax over l/n
  int modes_in_band = 0;               ///< distributed quarter-wave modes with f <= fmax
  double worst_difference = 0.0;       ///< max |f_lumped / f_distributed - 1| over them
  int required_segments = 1;           ///< smallest n meeting the tolerance
  [[nodiscard]] bool ok() const { return worst_difference <= kLumpingTolerance; }
};

/// Worst relative difference of the first modes (f <= fmax_hz) of `line` with `segments`
/// sections of its `section` form against the distributed line; 0 when no mode is in the band.
double lumpedModeDifference(const LineElement& line, int segments, double density, double fmax_hz,
                            int* modes_in_band = nullptr);

/// Smallest segment count whose own modes in the band are within `tolerance`.
int requiredSegments(const LineElement& line, double density, double fmax_hz,
                     double tolerance = kLumpingTolerance);

/// The check for every lumped `line` of the feed system.
std::vector<LumpingCheck> checkLumping(const FeedSystem& feed, double fmax_hz);
/// The same for every lumped `line` of every chain of the network.
std::vector<LumpingCheck> checkLumping(const Network& network, double fmax_hz);

}  // namespace lvstab::propulsion
