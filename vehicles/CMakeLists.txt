# Quadrotor airframe, rotors and motor lag, flight controller, rotary-wing power model, battery.
# Pure dynamics: no Bullet here; the engine owns the rigid bodies and applies these wrenches.
add_library(uavsim_vehicles
  src/battery.cpp
  src/charger.cpp
  src/flight_controller.cpp
  src/loop_stability.cpp
  src/quadrotor.cpp
  src/rotor_power_model.cpp)
add_library(uavsim::vehicles ALIAS uavsim_vehicles)
uavsim_export_library(uavsim_vehicles)
target_link_libraries(uavsim_vehicles PUBLIC Eigen3::Eigen PRIVATE uavsim_options)
