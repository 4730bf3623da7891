# The short fuzz budget of the test suite (tests/fuzz/fuzz.py; `make fuzz` runs it at length).
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: the fuzz_short test is not registered")
  return()
endif()
set(LVSTAB_FUZZ_MUTANTS 300 CACHE STRING "mutants run by the fuzz_short test")
set(fuzz_time_limit 20)
set(fuzz_memory_limit 3072)
set(fuzz_report_memory 1024)
if(CMAKE_CXX_FLAGS MATCHES "sanitize")
  # ASan reserves terabytes of address space and runs a few times slower.
  set(fuzz_time_limit 60)
  set(fuzz_memory_limit 0)
  set(fuzz_report_memory 4096)
endif()
add_test(NAME fuzz_short
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz.py
                 --lvstab $<TARGET_FILE:lvstab> --mutants ${LVSTAB_FUZZ_MUTANTS} --jobs 2
                 --time-limit ${fuzz_time_limit} --memory-limit-mb ${fuzz_memory_limit}
                 --report-memory-mb ${fuzz_report_memory}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz_short PROPERTIES TIMEOUT 900 LABELS fuzz)

# The fuzzer itself catches exit 4, signals, time-outs, non-strict JSON and partial output.
add_test(NAME fuzz_selftest
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_selftest.py)
set_tests_properties(fuzz_selftest PROPERTIES TIMEOUT 300 LABELS fuzz)
