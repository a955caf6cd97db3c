# Tower learning: each tower's 3-class classifier, trained with libtorch (CPU) on the frames it
# received and judged on the run's held-out set. Torch's headers are heavy (about 12 s a
# translation unit here), so only classifier.cpp and models.cpp include them; the public headers
# speak plain buffers.
add_library(uavsim_learning
  src/classifier.cpp
  src/models.cpp
  src/training_run.cpp)
add_library(uavsim::learning ALIAS uavsim_learning)
uavsim_export_library(uavsim_learning)
target_include_directories(uavsim_learning PRIVATE src)
target_link_libraries(uavsim_learning
  PUBLIC uavsim::records uavsim::world
  PRIVATE uavsim::render ${TORCH_LIBRARIES} nlohmann_json::nlohmann_json uavsim_options)
