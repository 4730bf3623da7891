# The Python package lvstab: python/lvstab/*.py plus the extension module lvstab._lvstab
# (pybind11). Built into ${PROJECT_BINARY_DIR}/python/lvstab/ (PYTHONPATH=build/python) and
# installed into ${LVSTAB_PYTHON_INSTALL_DIR}.
#
# The interpreter must have NumPy (Debian: python3-numpy, python3-pytest for the tests). When
# Python3_EXECUTABLE is not given, the first of /usr/bin/python3 and the python3 on PATH that
# imports numpy is used (a pyenv or venv python without NumPy is skipped).
if(NOT Python3_EXECUTABLE)
  find_program(lvstab_python_on_path python3)
  foreach(candidate /usr/bin/python3 ${lvstab_python_on_path})
    if(EXISTS ${candidate})
      execute_process(COMMAND ${candidate} -c "import numpy" RESULT_VARIABLE no_numpy
                      OUTPUT_QUIET ERROR_QUIET)
      if(no_numpy EQUAL 0)
        set(Python3_EXECUTABLE ${candidate} CACHE FILEPATH "Python interpreter with NumPy")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG REQUIRED)

set(LVSTAB_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/lvstab)
# NO_EXTRAS: no link-time optimization (a long link for no measurable gain here).
pybind11_add_module(lvstab_python MODULE NO_EXTRAS lvstab_module.cpp binding_common.cpp
                    sweep_binding.cpp flight_sweep_binding.cpp impedance_binding.cpp
                    dispersion_binding.cpp)
target_link_libraries(lvstab_python PRIVATE lvstab::lvstab lvstab_warnings)
set_target_properties(lvstab_python PROPERTIES OUTPUT_NAME _lvstab
                      LIBRARY_OUTPUT_DIRECTORY ${LVSTAB_PYTHON_PACKAGE_DIR})

file(GLOB lvstab_python_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lvstab/*.py)
foreach(source ${lvstab_python_sources})
  get_filename_component(name ${source} NAME)
  configure_file(${source} ${LVSTAB_PYTHON_PACKAGE_DIR}/${name} COPYONLY)
endforeach()

set(LVSTAB_PYTHON_INSTALL_DIR
    ${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages
    CACHE STRING "Where `cmake --install` puts the lvstab Python package (under the prefix)")
if(LVSTAB_INSTALL)
  install(TARGETS lvstab_python LIBRARY DESTINATION ${LVSTAB_PYTHON_INSTALL_DIR}/lvstab
          COMPONENT python)
  install(FILES ${lvstab_python_sources} DESTINATION ${LVSTAB_PYTHON_INSTALL_DIR}/lvstab
          COMPONENT python)
endif()
