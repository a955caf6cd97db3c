# The scenario schema (every key, declared once): small, so tests of other modules can read the
# paper scenario without the simulator.
add_library(uavsim_scenario_schema src/scenario_schema.cpp)
add_library(uavsim::scenario_schema ALIAS uavsim_scenario_schema)
uavsim_export_library(uavsim_scenario_schema)
target_link_libraries(uavsim_scenario_schema PRIVATE uavsim::scheduler uavsim::sensors uavsim::vehicles uavsim::world uavsim_options)

# The core: scenario loading, Bullet world ownership and stepping, run recording, and where the
# program's data is. It links neither the renderer nor libtorch (docs/architecture.md).
add_library(uavsim_core
  src/data_dir.cpp
  src/fork_join.cpp
  src/physics_world.cpp
  src/python_policy.cpp
  src/run.cpp
  src/scenario.cpp
  src/separation.cpp
  src/simulation.cpp)
add_library(uavsim::core ALIAS uavsim_core)
uavsim_export_library(uavsim_core)
# The source tree is where a program not installed finds its data (engine/src/data_dir.cpp).
# and its build tree where a Python policy's process finds the `uavsim` package
# (engine/src/python_policy.cpp).
target_compile_definitions(uavsim_core PRIVATE UAVSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               UAVSIM_BUILD_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")
target_link_libraries(uavsim_core
  PUBLIC uavsim::records uavsim::scenario_schema uavsim::scheduler uavsim::sensors uavsim::vehicles uavsim::world
  PRIVATE uavsim::assets PkgConfig::BULLET tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          uavsim_options)
