# A parent project that adds lvstab with add_subdirectory (see run_consumer_test.cmake): lvstab
# is then not the top-level project, so its tests, benchmarks and Python module are not
# configured, and lvstab::lvstab is available in the tree.
cmake_minimum_required(VERSION 3.22)
project(lvstab_parent LANGUAGES CXX)
add_subdirectory(${LVSTAB_SOURCE_DIR} lvstab)
foreach(target lvstab_model_tests lvstab_test_support lvstab_bench lvstab_python)
  if(TARGET ${target})
    message(FATAL_ERROR "lvstab as a subproject defines ${target}")
  endif()
endforeach()
if(NOT TARGET lvstab::lvstab)
  message(FATAL_ERROR "lvstab as a subproject: no lvstab::lvstab")
endif()
