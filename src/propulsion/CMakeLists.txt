lvstab_add_module(NAME propulsion DEPS lvstab::core lvstab::io)
