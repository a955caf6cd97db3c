# The run folder's records: file names, CSV headers, the readers of what is read back and the
# export of a run as JSON.
add_library(uavsim_records src/run_export.cpp src/run_folder.cpp)
add_library(uavsim::records ALIAS uavsim_records)
uavsim_export_library(uavsim_records)
target_link_libraries(uavsim_records PUBLIC uavsim::world Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json uavsim_options)
