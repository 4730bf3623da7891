# yaml-cpp stays behind io::Document (pimpl): only the sources include it.
lvstab_add_module(NAME io DEPS lvstab::core PRIVATE_DEPS yaml-cpp nlohmann_json::nlohmann_json)
