lvstab_add_module(NAME flight DEPS lvstab::core lvstab::io)
