# The command-line program. Each subcommand lives in commands/<name>.cpp and registers
# itself with the CommandRegistry (see command_registry.h). Its version is the library's
# (lvstab/version.h, generated from project(VERSION)).
file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(lvstab main.cpp command_registry.cpp cli_common.cpp ${command_sources})
target_include_directories(lvstab PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lvstab PRIVATE lvstab::lvstab CLI11::CLI11 lvstab_warnings)
set_target_properties(lvstab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# MPI for `lvstab dispersion` under mpirun (on when an MPI is found).
find_package(MPI COMPONENTS CXX QUIET)
option(LVSTAB_MPI "Build lvstab dispersion with MPI" ${MPI_CXX_FOUND})
if(LVSTAB_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
  target_link_libraries(lvstab PRIVATE MPI::MPI_CXX)
  target_compile_definitions(lvstab PRIVATE LVSTAB_HAVE_MPI)
endif()
