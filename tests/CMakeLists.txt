include(GoogleTest)
find_package(GTest REQUIRED)

add_library(lvstab_test_support STATIC support/test_support.cpp)
target_include_directories(lvstab_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(lvstab_test_support PUBLIC lvstab::core GTest::gtest PRIVATE lvstab_warnings)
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
# Command-line tests of the program as a whole.
lvstab_add_test_suite(NAME apps DEPS lvstab::core)

add_test(NAME format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})

# Mutation fuzzing of the shipped examples through the program (tests/fuzz/fuzz.py).
add_subdirectory(fuzz)
