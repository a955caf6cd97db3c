# Sweeps (docs/sweeps.md): a grid of runs from a TOML file, each flown by the program in a process
# of its own, gathered into results.csv.
add_library(uavsim_sweep src/sweep_file.cpp src/runner.cpp)
add_library(uavsim::sweep ALIAS uavsim_sweep)
uavsim_export_library(uavsim_sweep)
target_link_libraries(uavsim_sweep
  PUBLIC uavsim::core
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json uavsim_options)
