cmake_minimum_required(VERSION 3.22)
# The version is defined here and only here: it is generated into lvstab/version.h and into
# the package's version file.
project(lvstab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Coupled dynamics and stability of liquid launch vehicles")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The static libraries are linked into the Python extension module and into consumers' shared
# libraries.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Use ccache when it is installed (faster rebuilds; no effect on the result).
find_program(LVSTAB_CCACHE ccache)
if(LVSTAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LVSTAB_CCACHE})
endif()

# Tests, benchmarks and the Python module are built when lvstab is the top-level project (not
# when a parent project adds it with add_subdirectory / FetchContent), or when asked for.
option(LVSTAB_WERROR "Treat compiler warnings as errors" OFF)
option(LVSTAB_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(LVSTAB_BUILD_BENCH "Build the benchmarks" ${PROJECT_IS_TOP_LEVEL})
option(LVSTAB_BUILD_PYTHON "Build the Python module (pybind11)" ${PROJECT_IS_TOP_LEVEL})
option(LVSTAB_BUILD_APP "Build the lvstab command-line program" ON)
option(LVSTAB_INSTALL "Generate the install rules" ON)

include(GNUInstallDirs)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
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

# lvstab/version.h, generated from project(VERSION).
set(LVSTAB_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(cmake/version.h.in ${LVSTAB_GENERATED_INCLUDE_DIR}/lvstab/version.h @ONLY)

include(cmake/LvstabModule.cmake)

# Library modules, in dependency order.
set(LVSTAB_MODULES core io structure propulsion fit pogo flight model uncertainty report view)
foreach(module ${LVSTAB_MODULES})
  add_subdirectory(src/${module})
endforeach()

# The one target users link: lvstab::lvstab (every module and its dependencies).
add_library(lvstab_library INTERFACE)
foreach(module ${LVSTAB_MODULES})
  target_link_libraries(lvstab_library INTERFACE lvstab_${module})
endforeach()
set_target_properties(lvstab_library PROPERTIES EXPORT_NAME lvstab)
add_library(lvstab::lvstab ALIAS lvstab_library)

if(LVSTAB_BUILD_APP)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/lvstab)
endif()
if(LVSTAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(LVSTAB_INSTALL)
  include(cmake/LvstabInstall.cmake)
endif()

if(LVSTAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LVSTAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
