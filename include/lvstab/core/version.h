// lvstab — version of the library.
#pragma once

#include <string>

namespace lvstab {

/// "MAJOR.MINOR.PATCH".
std::string versionString();

}  // namespace lvstab
