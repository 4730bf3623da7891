lvstab_add_module(NAME model DEPS lvstab::core lvstab::io lvstab::structure lvstab::propulsion
                  lvstab::flight lvstab::pogo)
