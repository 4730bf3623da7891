# lvstab_add_module(NAME <module> [DEPS <targets>...] [PRIVATE_DEPS <targets>...])
# Builds the static library lvstab_<module> (exported as lvstab::<module>) from
# src/<module>/*.cpp, with the public headers in include/lvstab/<module>/. Internal headers
# stay in src/<module>/. DEPS appear in the public headers; PRIVATE_DEPS only in the sources.
function(lvstab_add_module)
  cmake_parse_arguments(ARG "" "NAME" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(target lvstab_${ARG_NAME})
  # Headers from the source tree (and the generated ones) when building, from
  # <prefix>/include once installed.
  set(include_dirs $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                   $<BUILD_INTERFACE:${LVSTAB_GENERATED_INCLUDE_DIR}>
                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(NOT sources)
    # A module with headers only (or not written yet).
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${include_dirs})
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  else()
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${include_dirs}
                                         PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # The warning flags are the project's own business: not part of the exported target.
    target_link_libraries(${target} PUBLIC ${ARG_DEPS}
                                    PRIVATE ${ARG_PRIVATE_DEPS} $<BUILD_INTERFACE:lvstab_warnings>)
  endif()
  add_library(lvstab::${ARG_NAME} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${ARG_NAME})
  set_property(GLOBAL APPEND PROPERTY LVSTAB_MODULE_TARGETS ${target})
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
  # The tests may include the modules' private headers (src/<module>/*_internal.h, never
  # installed) as "<module>/<name>_internal.h"; the installed targets do not see src/.
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  # CLI tests in any suite run build/lvstab (tests/support runLvstab): build it first.
  if(TARGET lvstab)
    add_dependencies(${target} lvstab)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                       PROPERTIES LABELS ${ARG_NAME})
endfunction()
