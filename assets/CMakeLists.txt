# Assets compiled into the program. The city and realistic scenarios are embedded so `uavsim run
# city` works from any folder; editing one re-runs the configure step that embeds it. The paper scenario, the base
# of all, is written from the scenario schema (engine/src/scenario_schema.cpp), and
# scenarios/paper.toml is that text for readers, kept current by a test.
foreach(name CITY REALISTIC)
  string(TOLOWER ${name} file)
  set(UAVSIM_${name}_SCENARIO ${CMAKE_CURRENT_SOURCE_DIR}/scenarios/${file}.toml)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${UAVSIM_${name}_SCENARIO})
  file(READ ${UAVSIM_${name}_SCENARIO} UAVSIM_${name}_SCENARIO_TEXT)
endforeach()
configure_file(embedded_scenarios.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp @ONLY)

add_library(uavsim_assets ${CMAKE_CURRENT_BINARY_DIR}/embedded_scenarios.cpp)
add_library(uavsim::assets ALIAS uavsim_assets)
uavsim_export_library(uavsim_assets)
target_link_libraries(uavsim_assets PRIVATE uavsim_options)
