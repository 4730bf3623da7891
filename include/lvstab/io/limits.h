// lvstab — limits on what a model file may contain, so that no file can make reading run
// away in time or memory. Each is far above what a vehicle model needs.
#pragma once

#include <cstddef>

namespace lvstab::io {

/// A model file is at most this large (the shipped examples are below 30 kB; parsing is
/// linear, about 5-20 us per value, so this bounds the time of reading any file to seconds).
inline constexpr std::size_t kMaxFileBytes = 4u << 20U;
/// Lists and maps nest at most this deep (a vehicle model nests about six levels).
inline constexpr std::size_t kMaxNestingDepth = 64;
/// A list or map has at most this many items (large structures come from `bars` with
/// `elements`, or from Matrix Market files, not from one YAML item per degree of freedom).
inline constexpr std::size_t kMaxCollectionSize = 100'000;
/// A file holds at most this many values in all, counting each use of an alias.
inline constexpr std::size_t kMaxTotalValues = 5'000'000;

}  // namespace lvstab::io
