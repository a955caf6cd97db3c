# The simulation: scenario loading, Bullet world ownership and stepping, run recording, and the
# `uavsim` command-line program (app/).
add_library(uavsim_engine
  src/dataset_run.cpp
  src/physics_world.cpp
  src/run.cpp
  src/run_video.cpp
  src/scenario.cpp
  src/simulation.cpp)
add_library(uavsim::engine ALIAS uavsim_engine)
target_include_directories(uavsim_engine PUBLIC include)
target_link_libraries(uavsim_engine
  PUBLIC uavsim::render uavsim::scheduler uavsim::vehicles uavsim::world
  PRIVATE uavsim::assets PkgConfig::BULLET tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json
          uavsim_options)

add_executable(uavsim app/main.cpp)
set_target_properties(uavsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_link_libraries(uavsim PRIVATE uavsim::engine uavsim::bench CLI11::CLI11 uavsim_options)
