# The paper's pipeline over the core: the videos of a run while it flies, the image dataset of a
# run folder, and comparisons of policies with their towers trained and their report.
add_library(uavsim_pipeline src/compare.cpp src/dataset_run.cpp src/run_video.cpp)
add_library(uavsim::pipeline ALIAS uavsim_pipeline)
uavsim_export_library(uavsim_pipeline)
target_link_libraries(uavsim_pipeline
  PUBLIC uavsim::core uavsim::learning uavsim::render
  PRIVATE nlohmann_json::nlohmann_json uavsim_options)
