// lvstab — version of the library.
#pragma once

#include <string>

namespace lvstab {

/// "MAJOR.MINOR.PATCH" of the compiled library (lvstab/version.h has the one of the headers;
/// both come from project(VERSION) in the top-level CMakeLists.txt).
std::string versionString();

}  // namespace lvstab
