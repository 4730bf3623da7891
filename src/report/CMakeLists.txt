lvstab_add_module(NAME report DEPS lvstab::core lvstab::io lvstab::pogo
                  nlohmann_json::nlohmann_json)
