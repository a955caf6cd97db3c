# The renderer: an OSMesa context (Mesa's llvmpipe; no display, no GPU), a scene built from
# assimp-loaded assets, cameras, frame read-back and PNG files. OSMesa, GL, assimp and libpng stay
# inside; the public headers speak plain structs.
add_library(uavsim_render
  src/asset_library.cpp
  src/camera.cpp
  src/dataset.cpp
  src/derived_meshes.cpp
  src/gl_program.cpp
  src/frame_planner.cpp
  src/gl_scene.cpp
  src/null_backend.cpp
  src/render_backend.cpp
  src/osmesa_backend.cpp
  src/osmesa_context.cpp
  src/png_io.cpp
  src/raw_gl_loop.cpp
  src/scene_builder.cpp
  src/segmentation.cpp
  src/shaders.cpp
  src/sun.cpp
  src/hud.cpp
  src/mipmaps.cpp
  src/video_writer.cpp
  src/detection_labels.cpp)
add_library(uavsim::render ALIAS uavsim_render)
uavsim_export_library(uavsim_render)
target_include_directories(uavsim_render PRIVATE src)
target_link_libraries(uavsim_render
  PUBLIC uavsim::records uavsim::sensors uavsim::world Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA assimp::assimp PNG::PNG PkgConfig::LIBAV Freetype::Freetype nlohmann_json::nlohmann_json
          uavsim_options)
