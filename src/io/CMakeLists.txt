lvstab_add_module(NAME io DEPS lvstab::core yaml-cpp nlohmann_json::nlohmann_json)
