# The run folder's records: file names, CSV headers, the readers of what is read back, the
# export of a run as JSON, and how output folders are written so that faults lose nothing.
add_library(uavsim_records src/run_export.cpp src/run_folder.cpp src/writing.cpp)
add_library(uavsim::records ALIAS uavsim_records)
uavsim_export_library(uavsim_records)
target_link_libraries(uavsim_records PUBLIC uavsim::world Eigen3::Eigen PRIVATE nlohmann_json::nlohmann_json uavsim_options)
