#include "lvstab/core/version.h"

namespace lvstab {

std::string versionString() { return "0.1.0"; }

}  // namespace lvstab
