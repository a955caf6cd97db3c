# The `uavsim` program: one file a subcommand, registered in main.cpp's table.
add_executable(uavsim
  main.cpp
  cli.cpp
  bench_command.cpp
  compare_command.cpp
  export_command.cpp
  policies_command.cpp
  power_command.cpp
  run_command.cpp
  scenario_command.cpp
  schedule_command.cpp
  sweep_command.cpp
  train_command.cpp)
set_target_properties(uavsim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_definitions(uavsim PRIVATE UAVSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(uavsim PRIVATE uavsim::pipeline uavsim::sweep uavsim::bench CLI11::CLI11 nlohmann_json::nlohmann_json uavsim_options)
uavsim_loads_torch_module(uavsim)
install(TARGETS uavsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
