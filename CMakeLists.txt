cmake_minimum_required(VERSION 3.25)
project(uavsim VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Physics-backed simulator of infrastructure-assisted multi-UAV surveillance networks")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(UAVSIM_BUILD_TESTS "Build the GoogleTest suites" ON)
include(cmake/UavsimSanitize.cmake)

find_package(PkgConfig REQUIRED)
# Debian ships Bullet in both precisions; the double build defines BT_USE_DOUBLE_PRECISION in its
# cflags, so headers and libraries agree (a 1.25 km map and 6,000 s energy integrals want doubles).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# The renderer: OSMesa (Mesa's llvmpipe, exports the GL API), assimp for meshes, libpng for images.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(assimp 5 REQUIRED CONFIG)
find_package(PNG REQUIRED)
# Video: H.264 in MP4 through FFmpeg's libraries (libx264 encoder); HUD text through FreeType.
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(Freetype REQUIRED)
# Tower training: Debian's libtorch (CPU build).
find_package(Torch REQUIRED)

# Project-wide compile settings carried by an interface target instead of global flags.
add_library(uavsim_options INTERFACE)
include(cmake/UavsimInstall.cmake)
uavsim_export_library(uavsim_options)
target_compile_options(uavsim_options INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
  # No fused multiply-add contraction: the same source gives the same bits on every x86-64,
  # which the byte-identical telemetry test depends on.
  -ffp-contract=off)

# uavsim_position_independent(<library>...): static libraries linked into a shared object (the
# Python module, the libtorch module of learning/) are compiled position-independent. Compiled so,
# a library's calls to its own functions could be replaced from outside at load time, which
# forbids inlining them: the renderer drew 8 % fewer frames a second (`bench render`
# render_fps_224 488-507 against 542-552). Nothing of uavsim is replaced so;
# -fno-semantic-interposition says as much and the inlining comes back (docs/python.md, its
# opening).
function(uavsim_position_independent)
  foreach(lib ${ARGN})
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endforeach()
endfunction()

add_subdirectory(assets)
add_subdirectory(sensors)
add_subdirectory(vehicles)
add_subdirectory(world)
add_subdirectory(scheduler)
add_subdirectory(records)
add_subdirectory(render)
add_subdirectory(learning)
add_subdirectory(engine)
add_subdirectory(pipeline)
add_subdirectory(sweep)
add_subdirectory(bench)
add_subdirectory(app)
add_subdirectory(python)
uavsim_install_package()

if(UAVSIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)  # after enable_testing: its replays are tests
