# Assets compiled into the program. The city scenario is embedded so `uavsim run city` works from
# any folder; editing it re-runs the configure step that embeds it. The paper scenario, the base
# of all, is written from the scenario schema (engine/src/scenario_schema.cpp), and
# scenarios/paper.toml is that text for readers, kept current by a test.
set(UAVSIM_CITY_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/city.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${UAVSIM_CITY_SCENARIO})
file(READ ${UAVSIM_CITY_SCENARIO} UAVSIM_CITY_SCENARIO_TEXT)
configure_file(embedded_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp @ONLY)

add_library(uavsim_assets ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
add_library(uavsim::assets ALIAS uavsim_assets)
uavsim_export_library(uavsim_assets)
target_link_libraries(uavsim_assets PRIVATE uavsim_options)
