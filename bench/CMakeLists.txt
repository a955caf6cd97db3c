# Benchmarks behind `uavsim bench`: each times the simulator against a baseline run in the same
# process and reports the ratio.
add_library(uavsim_bench src/physics_bench.cpp src/python_bench.cpp src/render_bench.cpp src/scheduler_bench.cpp src/train_bench.cpp)
add_library(uavsim::bench ALIAS uavsim_bench)
target_include_directories(uavsim_bench PUBLIC include)
target_link_libraries(uavsim_bench
  PRIVATE uavsim::pipeline PkgConfig::BULLET
          nlohmann_json::nlohmann_json uavsim_options)
