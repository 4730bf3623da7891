# CTest driver (cmake -P): installs the lvstab build into a temporary prefix, then configures,
# builds and runs tests/consumer (and the README's C++ snippet) against it, builds it again
# with pkg-config alone, configures lvstab as a subproject (tests/consumer/subproject), and
# imports the installed Python package.
#
#   -DBUILD_DIR=<lvstab build> -DSOURCE_DIR=<lvstab source> -DWORK_DIR=<scratch>
#   -DGENERATOR=<generator> [-DCXX=<compiler>] [-DPYTHON=<python3>]
#   [-DPYTHON_DIR=<relative site-packages>]
cmake_minimum_required(VERSION 3.22)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT code EQUAL 0)
    message(FATAL_ERROR "failed (${code}): ${ARGN}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(installed include/lvstab/version.h include/lvstab/model/vehicle.h
                  lib/cmake/lvstab/lvstabConfig.cmake lib/cmake/lvstab/lvstabConfigVersion.cmake
                  lib/pkgconfig/lvstab.pc)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "not installed: ${installed}")
  endif()
endforeach()
# No third-party parser in the public headers.
file(GLOB_RECURSE headers ${prefix}/include/lvstab/*.h)
foreach(header ${headers})
  file(STRINGS ${header} yaml_includes REGEX "yaml-cpp")
  if(yaml_includes)
    message(FATAL_ERROR "${header} includes yaml-cpp: ${yaml_includes}")
  endif()
endforeach()

# The private headers (src/<module>/*.h: internal steps of the algorithms, docs/architecture.md
# "Public and private headers") are not installed, under any name or directory; the installed
# headers are exactly include/lvstab/ (and the generated version.h), and each of them includes
# only installed headers. Every installed header is compiled by the consumer (all_headers.cpp).
file(GLOB_RECURSE private_headers RELATIVE ${SOURCE_DIR}/src ${SOURCE_DIR}/src/*.h)
if(NOT private_headers)
  message(FATAL_ERROR "no private headers found under ${SOURCE_DIR}/src")
endif()
file(GLOB_RECURSE installed_files RELATIVE ${prefix} ${prefix}/*)
foreach(private ${private_headers})
  get_filename_component(private_name ${private} NAME)
  foreach(installed ${installed_files})
    get_filename_component(installed_name ${installed} NAME)
    if(installed_name STREQUAL private_name)
      message(FATAL_ERROR "the private header src/${private} is installed as ${installed}")
    endif()
  endforeach()
endforeach()
file(GLOB_RECURSE public_headers RELATIVE ${SOURCE_DIR}/include ${SOURCE_DIR}/include/*.h)
file(GLOB_RECURSE installed_headers RELATIVE ${prefix}/include ${prefix}/include/*.h)
list(APPEND public_headers lvstab/version.h)
list(SORT public_headers)
list(SORT installed_headers)
if(NOT public_headers STREQUAL installed_headers)
  message(FATAL_ERROR "installed headers differ from include/:\n${installed_headers}\n"
                      "include/:\n${public_headers}")
endif()
set(all_headers_source "")
foreach(header ${installed_headers})
  file(STRINGS ${prefix}/include/${header} quoted_includes REGEX "^#include \"")
  foreach(line ${quoted_includes})
    string(REGEX REPLACE "^#include \"([^\"]+)\".*" "\\1" included "${line}")
    if(NOT EXISTS ${prefix}/include/${included})
      message(FATAL_ERROR "the installed ${header} includes \"${included}\", not installed")
    endif()
  endforeach()
  string(APPEND all_headers_source "#include \"${header}\"\n")
endforeach()
string(APPEND all_headers_source "int main() { return 0; }\n")
file(WRITE ${WORK_DIR}/all_headers.cpp "${all_headers_source}")

# The README's "Use it from C++" block: the first ```cpp block after that heading.
file(READ ${SOURCE_DIR}/README.md readme)
string(FIND "${readme}" "## Use it from C++" at)
if(at EQUAL -1)
  message(FATAL_ERROR "README.md has no '## Use it from C++' section")
endif()
string(SUBSTRING "${readme}" ${at} -1 section)
string(REGEX MATCH "```cpp\n(.*)" tail "${section}")
string(FIND "${CMAKE_MATCH_1}" "```" end)
string(SUBSTRING "${CMAKE_MATCH_1}" 0 ${end} snippet)
file(WRITE ${WORK_DIR}/readme_snippet.cpp "${snippet}")

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix}
    -DREADME_SNIPPET=${WORK_DIR}/readme_snippet.cpp -DALL_HEADERS=${WORK_DIR}/all_headers.cpp)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
set(example ${SOURCE_DIR}/examples/stage1_60s.yaml)
run(${WORK_DIR}/build/consumer ${example})
message(STATUS "consumer:\n${run_output}")
if(NOT run_output MATCHES "VERDICT: POGO STABLE")
  message(FATAL_ERROR "the consumer did not print the default example's verdict")
endif()
execute_process(COMMAND ${WORK_DIR}/build/readme_snippet WORKING_DIRECTORY ${SOURCE_DIR}
                RESULT_VARIABLE code OUTPUT_VARIABLE run_output ERROR_VARIABLE err)
if(NOT code EQUAL 0 OR NOT run_output MATCHES "POGO STABLE")
  message(FATAL_ERROR "README snippet: exit ${code}\n${run_output}\n${err}")
endif()
message(STATUS "README snippet:\n${run_output}")
execute_process(COMMAND ${WORK_DIR}/build/consumer ${WORK_DIR}/missing.yaml
                RESULT_VARIABLE code ERROR_VARIABLE err)
if(NOT code EQUAL 1 OR NOT err MATCHES "missing.yaml")
  message(FATAL_ERROR "a missing file: expected exit 1 naming the file, got ${code}: ${err}")
endif()

# pkg-config: the consumer compiled and linked with `pkg-config --cflags --libs lvstab` only.
find_program(PKG_CONFIG pkg-config)
if(PKG_CONFIG AND CXX)
  set(ENV{PKG_CONFIG_PATH} ${prefix}/lib/pkgconfig)
  run(${PKG_CONFIG} --cflags --libs lvstab)
  separate_arguments(pc_flags UNIX_COMMAND "${run_output}")
  run(${CXX} -std=c++20 -O1 ${SOURCE_DIR}/tests/consumer/main.cpp ${pc_flags}
      -o ${WORK_DIR}/pkg_config_consumer)
  run(${WORK_DIR}/pkg_config_consumer ${example})
  if(NOT run_output MATCHES "VERDICT: POGO STABLE")
    message(FATAL_ERROR "the pkg-config consumer: ${run_output}")
  endif()
endif()

# lvstab added with add_subdirectory: no tests, benchmarks or Python module (configure only).
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer/subproject -B ${WORK_DIR}/subproject
    -G ${GENERATOR} -DLVSTAB_SOURCE_DIR=${SOURCE_DIR})

# The installed Python package, from the prefix on PYTHONPATH.
if(PYTHON AND PYTHON_DIR)
  set(ENV{PYTHONPATH} ${prefix}/${PYTHON_DIR})
  # (A script file: CMake would split a -c program at its semicolons.)
  file(WRITE ${WORK_DIR}/import_lvstab.py
       "import sys\nimport lvstab\nprint(lvstab.__file__)\n"
       "print(lvstab.pogo(lvstab.load(sys.argv[1])).stable)\n")
  run(${PYTHON} ${WORK_DIR}/import_lvstab.py ${example})
  if(NOT run_output MATCHES "^${prefix}" OR NOT run_output MATCHES "True")
    message(FATAL_ERROR "python from the prefix: ${run_output}")
  endif()
endif()
