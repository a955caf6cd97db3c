# Grid map and regions, towers and charging panels, the waypoint plan and its epochs. Pure data.
add_library(uavsim_world src/region_events.cpp src/world.cpp)
add_library(uavsim::world ALIAS uavsim_world)
target_include_directories(uavsim_world PUBLIC include)
target_link_libraries(uavsim_world PUBLIC Eigen3::Eigen PRIVATE uavsim_options)
