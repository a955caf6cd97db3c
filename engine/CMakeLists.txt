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
  PUBLIC uavsim::learning uavsim::render uavsim::scheduler uavsim::vehicles uavsim::world
  PRIVATE uavsim::assets PkgConfig::BULLET tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          uavsim_options)

add_executable(uavsim app/main.cpp)
set_target_properties(uavsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(uavsim PRIVATE uavsim::engine uavsim::bench CLI11::CLI11 uavsim_options)
