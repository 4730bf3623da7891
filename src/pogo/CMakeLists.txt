lvstab_add_module(NAME pogo DEPS lvstab::core lvstab::structure lvstab::propulsion lvstab::fit)
