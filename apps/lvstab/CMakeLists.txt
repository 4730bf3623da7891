# The command-line program. Each subcommand lives in commands/<name>.cpp and registers
# itself with the CommandRegistry (see command_registry.h).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(lvstab main.cpp command_registry.cpp cli_common.cpp ${command_sources})
target_include_directories(lvstab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lvstab PRIVATE lvstab::model lvstab::pogo lvstab::fit lvstab::report lvstab::view
                                     CLI11::CLI11 lvstab_warnings)
target_compile_definitions(lvstab PRIVATE LVSTAB_VERSION="${PROJECT_VERSION}")
set_target_properties(lvstab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
