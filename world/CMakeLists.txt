# Grid map and regions, towers and charging panels, the waypoint plan and its epochs, and the
# generators of large scenarios. Pure data and pure functions.
add_library(uavsim_world src/generators.cpp src/region_events.cpp src/weather.cpp src/world.cpp)
add_library(uavsim::world ALIAS uavsim_world)
uavsim_export_library(uavsim_world)
target_link_libraries(uavsim_world PUBLIC Eigen3::Eigen PRIVATE uavsim_options)
