# The HTML report. The plotting library comes from the pinned npm package in
# third_party/npm (scripts/install-report-deps.sh) and is inlined into the library.
set(LVSTAB_PLOTLY_DIR ${PROJECT_SOURCE_DIR}/third_party/npm/node_modules/plotly.js-cartesian-dist-min)
set(LVSTAB_PLOTLY_JS ${LVSTAB_PLOTLY_DIR}/plotly-cartesian.min.js)
set(LVSTAB_PLOTLY_LICENSE ${LVSTAB_PLOTLY_DIR}/LICENSE)
if(NOT EXISTS ${LVSTAB_PLOTLY_JS})
  message(FATAL_ERROR "lvstab report: ${LVSTAB_PLOTLY_JS} is missing; run scripts/install-deps.sh "
                      "(it installs the pinned plotly.js with npm)")
endif()
file(READ ${LVSTAB_PLOTLY_DIR}/package.json plotly_package)
string(JSON LVSTAB_PLOTLY_VERSION GET "${plotly_package}" version)
string(JSON LVSTAB_PLOTLY_NAME GET "${plotly_package}" name)
enable_language(ASM)
configure_file(assets.S.in ${CMAKE_CURRENT_BINARY_DIR}/assets.S @ONLY)
set_property(SOURCE ${CMAKE_CURRENT_BINARY_DIR}/assets.S APPEND PROPERTY OBJECT_DEPENDS
             ${LVSTAB_PLOTLY_JS} ${LVSTAB_PLOTLY_LICENSE})
lvstab_add_module(NAME view DEPS lvstab::core lvstab::report lvstab::pogo lvstab::flight
                  lvstab::uncertainty
                  nlohmann_json::nlohmann_json fmt::fmt)
target_sources(lvstab_view PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/assets.S)
target_compile_definitions(lvstab_view PRIVATE
  LVSTAB_PLOTLY_LIBRARY="${LVSTAB_PLOTLY_NAME} ${LVSTAB_PLOTLY_VERSION}")
