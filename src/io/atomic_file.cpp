#include "lvstab/io/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <random>
#include <string>

#include "lvstab/core/error.h"

namespace lvstab::io {

void writeFileAtomically(const std::filesystem::path& path, std::string_view contents) {
  const std::filesystem::path parent =
      path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  if (!std::filesystem::is_directory(parent)) {
    throw InputError("cannot write '" + path.string() + "': directory '" + parent.string() +
                     "' does not exist");
  }
  if (std::filesystem::is_directory(path)) {
    throw InputError("cannot write '" + path.string() + "': it is a directory");
  }
  std::random_device device;
  const std::filesystem::path temp =
      parent / ("." + path.filename().string() + ".tmp" + std::to_string(device() % 1000000));
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) {
    throw InputError("cannot write '" + path.string() + "': " + std::strerror(errno));
  }
  const bool written = std::fwrite(contents.data(), 1, contents.size(), file) == contents.size();
  const bool flushed = std::fflush(file) == 0 && ::fsync(fileno(file)) == 0;
  const bool closed = std::fclose(file) == 0;
  if (!written || !flushed || !closed) {
    std::filesystem::remove(temp);
    throw InputError("cannot write '" + path.string() + "': write failed");
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::filesystem::remove(temp);
    throw InputError("cannot write '" + path.string() + "': " + ec.message());
  }
}

}  // namespace lvstab::io
