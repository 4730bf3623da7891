lvstab_add_module(NAME report DEPS lvstab::core lvstab::io nlohmann_json::nlohmann_json)
