// lvstab — output files written whole or not at all.
#pragma once

#include <filesystem>
#include <string_view>

namespace lvstab::io {

/// Writes `contents` to a temporary file beside `path`, flushes it and renames it over
/// `path`, so that a reader never sees a half-written file. Throws InputError naming the
/// path when the directory does not exist or cannot be written.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace lvstab::io
