#include "lvstab/io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "lvstab/core/error.h"

namespace lvstab::io {

namespace {

std::filesystem::path parentOf(const std::filesystem::path& path) {
  return path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
}

/// Writes `contents` to a fresh temporary file beside `path` and returns its name.
std::filesystem::path writeTemporary(const std::filesystem::path& path, std::string_view contents) {
  requireWritable(path);
  std::random_device device;
  const std::filesystem::path temp = parentOf(path) / ("." + path.filename().string() + ".tmp" +
                                                       std::to_string(device() % 1000000));
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) {
    throw InputError("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  const bool written = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw InputError("cannot write '" + path.string() + "': write failed");
  }
  return temp;
}

}  // namespace

void requireWritable(const std::filesystem::path& path) {
  const std::filesystem::path parent = parentOf(path);
  if (!std::filesystem::is_directory(parent)) {
    throw InputError("cannot write '" + path.string() + "': directory '" + parent.string() +
                     "' does not exist");
  }
  if (std::filesystem::is_directory(path)) {
    throw InputError("cannot write '" + path.string() + "': it is a directory");
  }
  if (::access(parent.c_str(), W_OK) != 0) {
    throw InputError("cannot write '" + path.string() + "': directory '" + parent.string() +
                     "' is not writable");
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  writeFilesAtomically({{path, std::string(contents)}});
}

void writeFilesAtomically(const std::vector<std::pair<std::filesystem::path, std::string>>& files) {
  std::vector<std::filesystem::path> temps;
  std::error_code ignored;
  try {
    for (const auto& [path, contents] : files) temps.push_back(writeTemporary(path, contents));
  } catch (const InputError&) {
    for (const std::filesystem::path& t : temps) std::filesystem::remove(t, ignored);
    throw;
  }
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::error_code ec;
    std::filesystem::rename(temps[i], files[i].first, ec);
    if (ec) {
      for (std::size_t j = i; j < temps.size(); ++j) std::filesystem::remove(temps[j], ignored);
      throw InputError("cannot write '" + files[i].first.string() + "': " + ec.message());
    }
  }
}

}  // namespace lvstab::io
