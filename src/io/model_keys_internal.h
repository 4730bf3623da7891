// lvstab io — internal: parsing the key table's choice lists (model_keys.h) (not installed; src/io
// and the tests only).
#pragma once

#include <string_view>
#include <vector>

namespace lvstab::io {

/// Splits a '|'-separated list ("line|pump") into its items.
std::vector<std::string_view> splitChoices(std::string_view list);

}  // namespace lvstab::io
