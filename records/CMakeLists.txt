# The run folder's records: file names, CSV headers and the readers of what is read back.
add_library(uavsim_records src/run_folder.cpp)
add_library(uavsim::records ALIAS uavsim_records)
uavsim_export_library(uavsim_records)
target_link_libraries(uavsim_records PUBLIC uavsim::world Eigen3::Eigen PRIVATE uavsim_options)
