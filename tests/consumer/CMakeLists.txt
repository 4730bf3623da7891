# A project outside the lvstab tree that uses the installed package (see run_consumer_test.cmake).
cmake_minimum_required(VERSION 3.22)
project(lvstab_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lvstab 0.1 CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE lvstab::lvstab)

# The "Use it from C++" snippet of README.md, extracted by the test.
if(README_SNIPPET)
  add_executable(readme_snippet ${README_SNIPPET})
  target_link_libraries(readme_snippet PRIVATE lvstab::lvstab)
endif()

# Every installed header in one translation unit, extracted by the test: the installed headers
# are self-sufficient (no private header of src/ needed).
if(ALL_HEADERS)
  add_executable(all_headers ${ALL_HEADERS})
  target_link_libraries(all_headers PRIVATE lvstab::lvstab)
endif()
