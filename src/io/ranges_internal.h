// lvstab io — internal: the lookup key of the range tables (ranges.h) (not installed; src/io and
// the tests only).
#pragma once

#include <string>
#include <string_view>

namespace lvstab::io {

/// The path pattern of a field path: indices as `[]`, the flight plane prefix removed,
/// schedule tables mapped to their field (see the header comment).
std::string rangePath(std::string_view field_path);

}  // namespace lvstab::io
