# Sweeps (docs/sweeps.md): a grid of runs from a TOML file, each flown by the program in a process
# of its own, gathered into results.csv.
# Under mpirun the ranks share the points out (src/mpi_sweep.cpp, the one file that sees MPI).
find_package(MPI REQUIRED COMPONENTS CXX)
add_library(uavsim_sweep src/sweep_file.cpp src/runner.cpp src/mpi_sweep.cpp)
add_library(uavsim::sweep ALIAS uavsim_sweep)
uavsim_export_library(uavsim_sweep)
target_link_libraries(uavsim_sweep
  PUBLIC uavsim::core
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json MPI::MPI_CXX uavsim_options)
# MPI's C interface only, not Open MPI's deprecated C++ one.
target_compile_definitions(uavsim_sweep PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
