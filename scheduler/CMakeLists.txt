# The MDP scheduler (docs/scheduler.md): state snapshot and its JSON form, one-epoch prediction,
# rewards, feasible matchings, exact / brute-force / large-fleet solvers, policies. Pure code: it
# sees a plain state snapshot, never Bullet or the engine; of the world it takes the project's
# random numbers alone (world/random.h, comp3's draws).
add_library(uavsim_scheduler
  src/brute_force_solver.cpp
  src/exact_solver.cpp
  src/large_fleet_solver.cpp
  src/lookahead_policy.cpp
  src/matching.cpp
  src/matching_counter.cpp
  src/matching_problem.cpp
  src/policy.cpp
  src/prediction.cpp
  src/random_matching.cpp
  src/reward.cpp
  src/state.cpp
  src/state_json.cpp)
add_library(uavsim::scheduler ALIAS uavsim_scheduler)
uavsim_export_library(uavsim_scheduler)
target_link_libraries(uavsim_scheduler
  PUBLIC Eigen3::Eigen
  PRIVATE uavsim::world nlohmann_json::nlohmann_json uavsim_options)
