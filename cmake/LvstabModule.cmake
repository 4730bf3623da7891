# lvstab_add_module(NAME <module> [DEPS <targets>...])
# Builds the static library lvstab_<module> from src/<module>/*.cpp, with the public
# headers in include/lvstab/<module>/. Internal headers stay in src/<module>/.
function(lvstab_add_module)
  cmake_parse_arguments(ARG "" "NAME" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(target lvstab_${ARG_NAME})
  if(NOT sources)
    # A module with headers only (or not written yet).
    add_library(${target} INTERFACE)
    add_library(lvstab::${ARG_NAME} ALIAS ${target})
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR}/include)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
    return()
  endif()
  add_library(${target} STATIC ${sources})
  add_library(lvstab::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE lvstab_warnings)
endfunction()

# lvstab_add_test_suite(NAME <module> DEPS <targets>...)
# One GoogleTest executable per module from tests/<module>/*_test.cpp.
function(lvstab_add_test_suite)
  cmake_parse_arguments(ARG "" "NAME" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${ARG_NAME}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target lvstab_${ARG_NAME}_tests)
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} lvstab_test_support GTest::gtest_main
                                          GTest::gmock lvstab_warnings)
  # CLI tests in any suite run build/lvstab (tests/support runLvstab): build it first.
  if(TARGET lvstab)
    add_dependencies(${target} lvstab)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS ${ARG_NAME})
endfunction()
