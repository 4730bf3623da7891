// lvstab — output files written whole or not at all.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lvstab::io {

/// Writes `contents` to a temporary file beside `path`, flushes it and renames it over
/// `path`, so that a reader never sees a half-written file. Throws InputError naming the
/// path when the directory does not exist or cannot be written.
void writeFileAtomically(const std::filesystem::path& path, std::string_view contents);

/// Throws InputError naming `path` unless it could be written now: its directory exists
/// and is writable and the path itself is not a directory.
void requireWritable(const std::filesystem::path& path);

/// Writes several files all or none: every file goes to a temporary beside it first; only
/// when all are written are they renamed over their paths. On a failure no temporary is
/// left and no path is touched; throws InputError naming the path that failed.
void writeFilesAtomically(const std::vector<std::pair<std::filesystem::path, std::string>>& files);

}  // namespace lvstab::io
