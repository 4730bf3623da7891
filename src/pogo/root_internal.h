// lvstab pogo — internal: classifying and sorting roots (root.h) (not installed; src/pogo and the
// tests only).
#pragma once

#include <vector>

#include "lvstab/pogo/root.h"

namespace lvstab::pogo {

/// Kind of a root for a band.
RootKind classify(Complex s, const Band& band);
/// Sorts: band roots first by frequency, then outside-band, real, rigid body.
void sortRoots(std::vector<Root>& roots);
/// How many consecutive entries from roots[i] on have its value: a root of multiplicity m is
/// listed m times, consecutively (exact_method.h).
int listedMultiplicity(const std::vector<Root>& roots, std::size_t i);

}  // namespace lvstab::pogo
