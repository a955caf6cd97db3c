# The MDP scheduler (state snapshot, feasible matchings, rewards, policies) arrives with the
# scheduling issue; the target exists now so the dependency graph is fixed from the start.
add_library(uavsim_scheduler INTERFACE)
add_library(uavsim::scheduler ALIAS uavsim_scheduler)
