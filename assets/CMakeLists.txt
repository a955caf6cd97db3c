# Assets compiled into the program. The built-in scenarios are embedded so `uavsim run` works from
# any folder; editing a TOML re-runs the configure step that embeds it.
set(UAVSIM_PAPER_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/paper.toml)
set(UAVSIM_CITY_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/city.toml)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${UAVSIM_PAPER_SCENARIO} ${UAVSIM_CITY_SCENARIO})
file(READ ${UAVSIM_PAPER_SCENARIO} UAVSIM_PAPER_SCENARIO_TEXT)
file(READ ${UAVSIM_CITY_SCENARIO} UAVSIM_CITY_SCENARIO_TEXT)
configure_file(embedded_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp @ONLY)

add_library(uavsim_assets ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
add_library(uavsim::assets ALIAS uavsim_assets)
target_include_directories(uavsim_assets PUBLIC include)
target_link_libraries(uavsim_assets PRIVATE uavsim_options)
