# Sensors, the parts a UAV carries besides its airframe: one header a kind (camera.h). Plain
# descriptions, read by the scenario and drawn by the renderer.
add_library(uavsim_sensors src/camera.cpp)
add_library(uavsim::sensors ALIAS uavsim_sensors)
uavsim_export_library(uavsim_sensors)
target_link_libraries(uavsim_sensors PRIVATE uavsim_options)
