# Install rules: headers, the module libraries, the exported CMake package (lvstab::lvstab)
# and a pkg-config file.
#
#   cmake --install build --prefix /opt/lvstab
#   find_package(lvstab 0.1 CONFIG REQUIRED)   # with CMAKE_PREFIX_PATH=/opt/lvstab
#   target_link_libraries(app PRIVATE lvstab::lvstab)
include(CMakePackageConfigHelpers)

set(LVSTAB_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lvstab)
get_property(lvstab_module_targets GLOBAL PROPERTY LVSTAB_MODULE_TARGETS)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/lvstab ${LVSTAB_GENERATED_INCLUDE_DIR}/lvstab
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT development)
install(TARGETS ${lvstab_module_targets} lvstab_library
        EXPORT lvstabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT lvstabTargets NAMESPACE lvstab:: DESTINATION ${LVSTAB_CMAKE_INSTALL_DIR}
        COMPONENT development)

configure_package_config_file(cmake/lvstabConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/lvstabConfig.cmake
                              INSTALL_DESTINATION ${LVSTAB_CMAKE_INSTALL_DIR})
# 0.x releases are not compatible with each other; 1.x and above within a major version.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(lvstab_compatibility SameMinorVersion)
else()
  set(lvstab_compatibility SameMajorVersion)
endif()
write_basic_package_version_file(${PROJECT_BINARY_DIR}/lvstabConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY ${lvstab_compatibility})
install(FILES ${PROJECT_BINARY_DIR}/lvstabConfig.cmake
              ${PROJECT_BINARY_DIR}/lvstabConfigVersion.cmake
        DESTINATION ${LVSTAB_CMAKE_INSTALL_DIR} COMPONENT development)

# pkg-config: the module libraries in link order (a module before the ones it uses).
set(LVSTAB_PC_LIBS "")
foreach(module model report pogo flight fit propulsion structure io core)
  string(APPEND LVSTAB_PC_LIBS " -llvstab_${module}")
endforeach()
# Relocatable: the prefix is found from the .pc file's own directory, so that
# `cmake --install --prefix P` gives a file that is right under P.
file(RELATIVE_PATH LVSTAB_PC_PREFIX_FROM_PCFILEDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" LVSTAB_PC_PREFIX_FROM_PCFILEDIR "${LVSTAB_PC_PREFIX_FROM_PCFILEDIR}")
configure_file(cmake/lvstab.pc.in ${PROJECT_BINARY_DIR}/lvstab.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/lvstab.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT development)

if(TARGET lvstab)
  install(TARGETS lvstab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()
