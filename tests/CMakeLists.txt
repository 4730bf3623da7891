include(GoogleTest)
find_package(GTest REQUIRED)

add_library(lvstab_test_support STATIC support/test_support.cpp)
target_include_directories(lvstab_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(lvstab_test_support PUBLIC lvstab::core GTest::gtest nlohmann_json::nlohmann_json
                                          PRIVATE lvstab_warnings)
target_compile_definitions(lvstab_test_support PRIVATE
  LVSTAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  LVSTAB_BINARY_DIR="${PROJECT_BINARY_DIR}")

lvstab_add_test_suite(NAME core DEPS lvstab::core)
lvstab_add_test_suite(NAME io DEPS lvstab::io)
lvstab_add_test_suite(NAME report DEPS lvstab::report)
lvstab_add_test_suite(NAME structure DEPS lvstab::structure lvstab::model)
lvstab_add_test_suite(NAME propulsion DEPS lvstab::propulsion lvstab::model)
lvstab_add_test_suite(NAME fit DEPS lvstab::fit)
lvstab_add_test_suite(NAME pogo DEPS lvstab::pogo lvstab::model)
lvstab_add_test_suite(NAME flight DEPS lvstab::flight lvstab::model)
lvstab_add_test_suite(NAME model DEPS lvstab::model)
find_package(Boost 1.74 REQUIRED)
lvstab_add_test_suite(NAME uncertainty DEPS lvstab::uncertainty lvstab::model lvstab::report Boost::headers)
lvstab_add_test_suite(NAME view DEPS lvstab::view lvstab::model)
# Command-line tests of the program as a whole.
lvstab_add_test_suite(NAME apps DEPS lvstab::core)

add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# The installed package: cmake --install into a temporary prefix, then a consumer project
# (tests/consumer and the README's C++ snippet) built and run against it.
if(LVSTAB_INSTALL)
  set(consumer_args -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                    -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer_test -DGENERATOR=${CMAKE_GENERATOR}
                    -DCXX=${CMAKE_CXX_COMPILER})
  if(LVSTAB_BUILD_PYTHON)
    list(APPEND consumer_args -DPYTHON=${Python3_EXECUTABLE}
                              -DPYTHON_DIR=${LVSTAB_PYTHON_INSTALL_DIR})
  endif()
  add_test(NAME consumer_package
           COMMAND ${CMAKE_COMMAND} ${consumer_args} -P
                   ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
  set_tests_properties(consumer_package PROPERTIES LABELS package TIMEOUT 600)
endif()

# The Python module (pytest), against the built package in build/python.
if(LVSTAB_BUILD_PYTHON)
  add_test(NAME python_tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES LABELS python TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;LVSTAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};LVSTAB_EXECUTABLE=$<TARGET_FILE:lvstab>")
endif()
# The HTML report in a real browser (headless Chromium; skipped only without the browser).
add_test(NAME report_browser
         COMMAND ${PROJECT_SOURCE_DIR}/tests/view/browser_test.sh $<TARGET_FILE:lvstab>
                 ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/report_browser)
set_tests_properties(report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS view)
# docs/tutorial.md run as written: its files, its commands, their exit codes and key lines.
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
add_test(NAME tutorial
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/docs/tutorial_test.py
                 $<TARGET_FILE:lvstab> ${PROJECT_SOURCE_DIR})
set_tests_properties(tutorial PROPERTIES LABELS docs TIMEOUT 300)
# The JSON Schema of the model file: fresh, the examples valid, invalid files rejected by the
# schema and the reader alike (python3-jsonschema, python3-yaml).
add_test(NAME schema
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/io/schema_test.py
                 $<TARGET_FILE:lvstab> ${PROJECT_SOURCE_DIR})
set_tests_properties(schema PROPERTIES LABELS io TIMEOUT 300)
# Mutation fuzzing of the shipped examples through the program (tests/fuzz/fuzz.py).
add_subdirectory(fuzz)
# lvstab dispersion: bit-identical for 1 thread, 2 threads and mpirun -n 2 (LVSTAB_MPI).
set(lvstab_mpirun "")
if(LVSTAB_MPI AND MPIEXEC_EXECUTABLE)
  set(lvstab_mpirun ${MPIEXEC_EXECUTABLE})
endif()
add_test(NAME dispersion_parallel_identity
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/uncertainty/parallel_identity_test.sh
                 $<TARGET_FILE:lvstab> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/dispersion_identity "${lvstab_mpirun}")
set_tests_properties(dispersion_parallel_identity PROPERTIES TIMEOUT 300 LABELS uncertainty)
