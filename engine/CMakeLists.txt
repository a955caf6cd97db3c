# The scenario schema (every key, declared once): small, so tests of other modules can read the
# paper scenario without the simulator.
add_library(uavsim_scenario_schema src/scenario_schema.cpp)
add_library(uavsim::scenario_schema ALIAS uavsim_scenario_schema)
target_include_directories(uavsim_scenario_schema PUBLIC include)
target_link_libraries(uavsim_scenario_schema PRIVATE uavsim::scheduler uavsim::vehicles uavsim::world uavsim_options)

# The simulation: scenario loading, Bullet world ownership and stepping, run recording, and the
# `uavsim` command-line program (app/).
add_library(uavsim_engine
  src/atomic_file.cpp
  src/compare.cpp
  src/dataset_run.cpp
  src/fork_join.cpp
  src/physics_world.cpp
  src/run.cpp
  src/run_video.cpp
  src/scenario.cpp
  src/separation.cpp
  src/simulation.cpp)
add_library(uavsim::engine ALIAS uavsim_engine)
target_include_directories(uavsim_engine PUBLIC include)
# scripts/report (Debian's python3-matplotlib) draws the reports' plots.
target_compile_definitions(uavsim_engine PRIVATE UAVSIM_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(uavsim_engine
  PUBLIC uavsim::learning uavsim::records uavsim::render uavsim::scenario_schema uavsim::scheduler uavsim::vehicles uavsim::world
  PRIVATE uavsim::assets PkgConfig::BULLET tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          uavsim_options)

add_executable(uavsim
  app/main.cpp
  app/cli.cpp
  app/bench_command.cpp
  app/compare_command.cpp
  app/policies_command.cpp
  app/power_command.cpp
  app/run_command.cpp
  app/scenario_command.cpp
  app/schedule_command.cpp
  app/train_command.cpp)
set_target_properties(uavsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(uavsim PRIVATE uavsim::engine uavsim::bench CLI11::CLI11 uavsim_options)
