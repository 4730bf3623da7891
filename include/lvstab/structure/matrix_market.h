// lvstab — Matrix Market files (https://math.nist.gov/MatrixMarket/formats.html).
//
// What an analyst exports from an FE code: `%%MatrixMarket matrix coordinate real general`
// (or `symmetric`, or `array` instead of `coordinate`; `integer` is accepted as real).
// Symmetric files store one triangle; the other is filled in. Entries listed twice in a
// coordinate file are summed (as FE assembly does).
#pragma once

#include <filesystem>

#include "lvstab/core/eigen_types.h"

namespace lvstab::structure {

/// Reads a real matrix. Throws InputError "<file>:<line>: <what was expected>, found <...>" for
/// an unreadable file, a bad header (complex, pattern, hermitian, skew-symmetric are refused),
/// a bad size line, an index out of range, a missing or non-finite value, too few or too many
/// entries, or an entry above the diagonal of a symmetric file.
SparseMatrixd readMatrixMarket(const std::filesystem::path& path);

/// Writes a matrix as `coordinate real general` (or `symmetric`: lower triangle only), whole or
/// not at all, with 17 significant digits. Throws InputError when the file cannot be written.
void writeMatrixMarket(const std::filesystem::path& path, const SparseMatrixd& matrix,
                       bool symmetric);

}  // namespace lvstab::structure
