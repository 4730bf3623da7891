cmake_minimum_required(VERSION 3.22)
project(lvstab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Coupled dynamics and stability of liquid launch vehicles")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Use ccache when it is installed (faster rebuilds; no effect on the result).
find_program(LVSTAB_CCACHE ccache)
if(LVSTAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LVSTAB_CCACHE})
endif()

option(LVSTAB_WERROR "Treat compiler warnings as errors" OFF)
option(LVSTAB_BUILD_TESTS "Build the test suite" ON)
option(LVSTAB_BUILD_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)

# Warning flags shared by every target of the project (third-party headers are SYSTEM).
add_library(lvstab_warnings INTERFACE)
target_compile_options(lvstab_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
                       -Wnull-dereference -Wimplicit-fallthrough
                       # GCC 12 reports false -Wrestrict positives inside libstdc++ string
                       # concatenation at -O2/-O3 (GCC bug 105329).
                       -Wno-restrict)
if(LVSTAB_WERROR)
  target_compile_options(lvstab_warnings INTERFACE -Werror)
endif()

include(cmake/LvstabModule.cmake)

# Library modules, in dependency order.
foreach(module core io report structure propulsion fit pogo flight model view)
  add_subdirectory(src/${module})
endforeach()

add_subdirectory(apps/lvstab)

if(LVSTAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LVSTAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
