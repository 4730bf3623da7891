lvstab_add_module(NAME report DEPS lvstab::core lvstab::io lvstab::pogo lvstab::flight lvstab::model
                  lvstab::uncertainty
                  nlohmann_json::nlohmann_json)
