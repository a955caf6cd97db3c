# Tower learning: each tower's 3-class classifier, trained with libtorch (CPU) on the frames it
# received and judged on the run's held-out set. The library itself does not link libtorch: what
# runs libtorch (reading and resampling images, training) is a module of its own,
# libuavsim_learning_torch.so, which the library loads at its first call (src/torch_module.h), so
# the programs linking it start without libtorch's 0.55 s of relocations (docs/learning.md,
# "libtorch on demand"). Torch's headers are heavy (about 12 s a translation unit here), so only
# the module's two files include them; the public headers speak plain buffers.
add_library(uavsim_learning
  src/classifier.cpp
  src/torch_module.cpp
  src/training_run.cpp)
add_library(uavsim::learning ALIAS uavsim_learning)
uavsim_export_library(uavsim_learning)
target_include_directories(uavsim_learning PRIVATE src)
target_link_libraries(uavsim_learning
  PUBLIC uavsim::records uavsim::world
  PRIVATE nlohmann_json::nlohmann_json uavsim_options ${CMAKE_DL_LIBS})
# The module and the library agree on the version (src/torch_module.h).
target_compile_definitions(uavsim_learning PRIVATE UAVSIM_VERSION="${PROJECT_VERSION}")

# The module: lib/uavsim/ of the build tree and of the installed prefix. It exports the one
# symbol of its function table (src/torch_module.map); the static libraries it holds, compiled
# position-independent for it, stay inside.
add_library(uavsim_learning_torch MODULE src/torch_training.cpp src/models.cpp)
target_include_directories(uavsim_learning_torch PRIVATE src)
target_link_libraries(uavsim_learning_torch PRIVATE uavsim_learning uavsim::render ${TORCH_LIBRARIES} uavsim_options)
target_compile_definitions(uavsim_learning_torch PRIVATE UAVSIM_VERSION="${PROJECT_VERSION}")
uavsim_position_independent(uavsim_learning uavsim_render uavsim_records uavsim_sensors uavsim_world)
set_target_properties(uavsim_learning_torch PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib/uavsim
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  INSTALL_RPATH_USE_LINK_PATH ON
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/torch_module.map)
target_link_options(uavsim_learning_torch PRIVATE LINKER:--exclude-libs,ALL
  LINKER:--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/torch_module.map)
install(TARGETS uavsim_learning_torch LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/uavsim)
# Users of the installed package find the module through their program's run path.
target_link_options(uavsim_learning INTERFACE
  "$<INSTALL_INTERFACE:LINKER:-rpath,$<INSTALL_PREFIX>/${CMAKE_INSTALL_LIBDIR}/uavsim>")

# uavsim_loads_torch_module(<target>): <target>, a program of the build that trains, is built
# after the module and finds it from the build tree (and, installed, from its prefix's
# lib/uavsim/).
function(uavsim_loads_torch_module target)
  file(RELATIVE_PATH bin_to_module ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/uavsim)
  add_dependencies(${target} uavsim_learning_torch)
  set_property(TARGET ${target} APPEND PROPERTY BUILD_RPATH $<TARGET_FILE_DIR:uavsim_learning_torch>)
  set_property(TARGET ${target} APPEND PROPERTY INSTALL_RPATH "$ORIGIN/${bin_to_module}")
endfunction()
