lvstab_add_module(NAME structure DEPS lvstab::core lvstab::io)
# Spectra (header-only) is used by the sources only.
target_include_directories(lvstab_structure SYSTEM PRIVATE ${SPECTRA_INCLUDE_DIR})
