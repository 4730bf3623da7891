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

}  // namespace lvstab::pogo
