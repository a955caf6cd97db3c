# The Python module `uavsim` (docs/python.md): pybind11 over the core, built into
# build/python/uavsim/ (import it with PYTHONPATH=build/python) and installed into the prefix's
# site-packages.
# Debian's python3, which has python3-numpy (a python3 first on the PATH may not).
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

# The module is a shared object, so the static libraries it links are position-independent: the
# core, the renderer and what they link.
uavsim_position_independent(uavsim_core uavsim_records uavsim_scenario_schema uavsim_scheduler
  uavsim_sensors uavsim_vehicles uavsim_world uavsim_assets uavsim_render uavsim_frames)

pybind11_add_module(uavsim_python MODULE src/module.cpp src/scheduling_core.cpp)
set_target_properties(uavsim_python PROPERTIES
  OUTPUT_NAME _uavsim
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/uavsim)
target_link_libraries(uavsim_python PRIVATE uavsim::core uavsim::frames uavsim_options)

# The package's Python files beside the extension, in the build tree and installed.
set(UAVSIM_PYTHON_FILES uavsim/__init__.py uavsim/env.py uavsim/learned.py uavsim/policy_host.py)
foreach(file ${UAVSIM_PYTHON_FILES})
  configure_file(${file} ${CMAKE_BINARY_DIR}/python/${file} COPYONLY)
endforeach()
set(UAVSIM_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages/uavsim)
install(TARGETS uavsim_python LIBRARY DESTINATION ${UAVSIM_PYTHON_INSTALL_DIR})
install(FILES ${UAVSIM_PYTHON_FILES} DESTINATION ${UAVSIM_PYTHON_INSTALL_DIR})
