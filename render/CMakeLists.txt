# The OSMesa renderer arrives with the rendering issue; the target exists now so the dependency
# graph is fixed from the start.
add_library(uavsim_render INTERFACE)
add_library(uavsim::render ALIAS uavsim_render)
