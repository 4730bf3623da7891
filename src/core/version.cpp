#include "lvstab/core/version.h"

#include "lvstab/version.h"

namespace lvstab {

std::string versionString() { return kVersion; }

}  // namespace lvstab
