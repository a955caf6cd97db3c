include(GoogleTest)

# One test executable per module, mirroring the source tree.
function(uavsim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main uavsim_options)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "UAVSIM_BIN=$<TARGET_FILE:uavsim>")
endfunction()

uavsim_add_test(vehicles_test
  SOURCES vehicles/quadrotor_test.cpp vehicles/rotor_power_model_test.cpp
  LIBS uavsim::vehicles)

uavsim_add_test(physics_test
  SOURCES engine/physics_regression_test.cpp
  LIBS uavsim::engine)
