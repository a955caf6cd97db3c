# A project outside uavsim, built against the installed package as a user's would be
# (tests/CMakeLists.txt, consumer.install_and_build): find_package(uavsim) and nothing of the
# source tree.
cmake_minimum_required(VERSION 3.25)
project(uavsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(uavsim 0.1 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE uavsim::core uavsim::render uavsim::learning)
# The installed data, where the package says it is.
target_compile_definitions(consumer PRIVATE CONSUMER_DATA_DIR="${uavsim_DATA_DIR}")
