// lvstab — opening a vehicle model file.
//
// A vehicle model is one YAML (or JSON) file in SI units with these top-level sections,
// each optional but at least one required:
//
//   name: "..."            # free text
//   description: "..."     # free text
//   structure:  ...        # longitudinal structural model (lvstab/structure)
//   propulsion: ...        # propellant feed system (lvstab/propulsion)
//   pogo:       ...        # POGO analysis settings (lvstab/pogo)
//   flight:     ...        # short-period (attitude) model (lvstab/flight)
#pragma once

#include <filesystem>
#include <memory>

#include "lvstab/io/document.h"

namespace lvstab::model {

/// Parses the file and checks its top-level keys. Throws ModelFileError for a file that
/// cannot be read or parsed, an unknown top-level key, or a file with no section.
std::unique_ptr<io::Document> openVehicleFile(const std::filesystem::path& path);

/// The same, from text (for tests); `name` stands for the file name in messages.
std::unique_ptr<io::Document> openVehicleText(const std::string& text, const std::string& name);

}  // namespace lvstab::model
