include(GoogleTest)

# One test executable per module, mirroring the source tree.
function(uavsim_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main uavsim_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/
  # The source tree's assets, for tests that render with the authored models.
  target_compile_definitions(${name} PRIVATE UAVSIM_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  # The executable's name prefixes its tests, so `ctest -R engine` selects one module.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_PREFIX "${name}."
    PROPERTIES ENVIRONMENT "UAVSIM_BIN=$<TARGET_FILE:uavsim>")
endfunction()

uavsim_add_test(vehicles_test
  SOURCES vehicles/battery_test.cpp vehicles/loop_stability_test.cpp vehicles/quadrotor_test.cpp
          vehicles/rotor_power_model_test.cpp
  LIBS uavsim::vehicles)

uavsim_add_test(physics_test
  SOURCES engine/physics_regression_test.cpp engine/parallel_step_test.cpp engine/deaths_test.cpp
  LIBS uavsim::core nlohmann_json::nlohmann_json)

uavsim_add_test(engine_test
  SOURCES engine/scenario_test.cpp
          engine/scenario_schema_test.cpp
          engine/airspace_test.cpp
          engine/charging_test.cpp
          engine/energy_test.cpp
          engine/run_recorder_test.cpp
          engine/data_dir_test.cpp
          engine/sensors_scenario_test.cpp
          engine/cli_test.cpp
          engine/faults_test.cpp
          engine/generated_scenario_test.cpp
          engine/separation_test.cpp
          engine/mutated_inputs_test.cpp
  LIBS uavsim::core nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
add_dependencies(engine_test uavsim)  # cli_test.cpp runs the program (UAVSIM_BIN)
# mutated_inputs_test.cpp mutates the fuzz targets' seed corpus.
target_compile_definitions(engine_test PRIVATE UAVSIM_FUZZ_CORPUS_DIR="${PROJECT_SOURCE_DIR}/fuzz/corpus")

uavsim_add_test(sweep_test
  SOURCES sweep/sweep_test.cpp
  LIBS uavsim::sweep)
add_dependencies(sweep_test uavsim)  # its sweeps are flown by the program (UAVSIM_BIN)

uavsim_add_test(pipeline_test
  SOURCES pipeline/run_video_test.cpp
  LIBS uavsim::pipeline PkgConfig::LIBAV)  # support/video.h decodes

uavsim_add_test(records_test
  SOURCES records/run_folder_test.cpp records/writing_test.cpp
  LIBS uavsim::records)

uavsim_add_test(world_test
  SOURCES world/region_events_test.cpp world/generators_test.cpp world/random_test.cpp world/weather_test.cpp
  LIBS uavsim::world)

uavsim_add_test(scheduler_test
  SOURCES scheduler/matching_test.cpp
          scheduler/policy_test.cpp
          scheduler/prediction_test.cpp
          scheduler/reward_test.cpp
          scheduler/scheduler_fixtures.cpp
          scheduler/solvers_budget_test.cpp
          scheduler/solvers_test.cpp
          scheduler/state_json_test.cpp
          scheduler/state_test.cpp
  LIBS uavsim::scheduler uavsim::scenario_schema tomlplusplus::tomlplusplus)

# The video test decodes what it wrote, so it uses libavformat/libavcodec itself.
uavsim_add_test(video_test SOURCES render/video_writer_test.cpp render/hud_test.cpp
  LIBS uavsim::render PkgConfig::LIBAV)

# The renderer, on its own tiny assets (and on the authored ones where they are there). libpng
# reads 16-bit depth files back.
uavsim_add_test(render_test
  SOURCES render/asset_library_test.cpp
          render/camera_test.cpp
          render/dataset_test.cpp
          render/detection_labels_test.cpp
          render/frame_planner_test.cpp
          render/mipmaps_test.cpp
          render/osmesa_backend_test.cpp
          render/png_io_test.cpp
          render/scene_builder_test.cpp
          render/sun_test.cpp
  LIBS uavsim::render PNG::PNG nlohmann_json::nlohmann_json)
# The renderer's CPU stage is tested on its own, through its private header (render/src).
target_include_directories(render_test PRIVATE ${PROJECT_SOURCE_DIR}/render/src)

# Tower learning on synthetic images (libtorch, CPU, one thread).
uavsim_add_test(learning_test
  SOURCES learning/classifier_test.cpp learning/training_run_test.cpp
  LIBS uavsim::learning uavsim::render nlohmann_json::nlohmann_json)
uavsim_loads_torch_module(learning_test)

# scripts/report (the HTML reports) on tiny synthetic run folders. Debian's python3, which has
# python3-matplotlib; UAVSIM_REPORT names the script under test.
add_test(NAME scripts.report
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/report_test.py)
set_tests_properties(scripts.report PROPERTIES
  ENVIRONMENT "UAVSIM_REPORT=${PROJECT_SOURCE_DIR}/scripts/report;UAVSIM_BIN=$<TARGET_FILE:uavsim>" TIMEOUT 600)

# The Python module (tests/python), with Debian's python3 (numpy) and the module from the build
# tree: the module itself, the scheduling environments, Python policies in the program, and the
# learned scheduler (which trains quick runs of scripts/train-scheduler).
foreach(suite module env policies learned)
  add_test(NAME python.${suite}
    COMMAND /usr/bin/python3 -m unittest -v test_${suite}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(python.${suite} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;UAVSIM_BIN=$<TARGET_FILE:uavsim>" TIMEOUT 600)
endforeach()

# Every deliberate bug of tests/mutants.toml still applies to the sources: a change that moves a
# mutant's line fails here, not at the next (long) mutant run.
add_test(NAME scripts.mutants_apply
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/mutants --stale)

# The reference of every scenario key and the paper scenario's file say what the schema says.
add_test(NAME scripts.scenario_keys
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/scenario-keys --check --bin $<TARGET_FILE:uavsim>)

# The paper scenario's golden digest (scripts/golden, tests/golden/paper.digest): one test a seed,
# each flying the scenario with --no-render and with its dataset.
foreach(seed 1 2)
  add_test(NAME golden.paper_seed${seed}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/golden --check --seed ${seed} --bin $<TARGET_FILE:uavsim>)
  set_tests_properties(golden.paper_seed${seed} PROPERTIES TIMEOUT 900)
endforeach()

# The installed package: `cmake --install` into a prefix that is then moved, tests/consumer built
# against it with find_package(uavsim) and run, and the installed program run from there.
add_test(NAME consumer.install_and_build
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run-test ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/consumer-test)
set_tests_properties(consumer.install_and_build PROPERTIES TIMEOUT 600)
