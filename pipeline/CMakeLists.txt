# The paper's pipeline over the core: the videos of a run while it flies, the image dataset of a
# run folder, and comparisons of policies with their towers trained and their report.
# Its drawing half, the videos and the dataset, links the core and the renderer but not libtorch,
# so the Python module can draw through it (docs/architecture.md).
add_library(uavsim_frames src/dataset_run.cpp src/run_video.cpp)
add_library(uavsim::frames ALIAS uavsim_frames)
uavsim_export_library(uavsim_frames)
target_link_libraries(uavsim_frames
  PUBLIC uavsim::core uavsim::render
  PRIVATE nlohmann_json::nlohmann_json uavsim_options)

# Comparisons are sweeps (uavsim::sweep), each run and training a process of the program.
add_library(uavsim_pipeline src/compare.cpp)
add_library(uavsim::pipeline ALIAS uavsim_pipeline)
uavsim_export_library(uavsim_pipeline)
target_link_libraries(uavsim_pipeline
  PUBLIC uavsim::frames uavsim::learning uavsim::sweep
  PRIVATE nlohmann_json::nlohmann_json uavsim_options)
