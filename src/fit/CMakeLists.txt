lvstab_add_module(NAME fit DEPS lvstab::core lvstab::io)
