# The fuzz targets (docs/testing.md, "Fuzzing"), one LLVMFuzzerTestOneInput each:
# - with -DUAVSIM_FUZZ=ON (clang, build-fuzz/, scripts/fuzz TARGET SECONDS) as libFuzzer programs
#   fuzz_<target>, the whole tree instrumented for coverage, ASan and UBSan;
# - in every other build as fuzz_replay_<target>, which the suite runs over the target's seed
#   corpus (fuzz/corpus/<target>/) and the findings kept as regressions (fuzz/regressions/<target>/).
set(uavsim_fuzz_targets scenario state_json sweep run_records)
set(uavsim_fuzz_libs_scenario uavsim::core)
set(uavsim_fuzz_libs_state_json uavsim::scheduler)
set(uavsim_fuzz_libs_sweep uavsim::sweep)
set(uavsim_fuzz_libs_run_records uavsim::records)
foreach(target ${uavsim_fuzz_targets})
  if(UAVSIM_FUZZ)
    add_executable(fuzz_${target} ${target}_fuzz.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    set(program fuzz_${target})
  else()
    add_executable(fuzz_replay_${target} ${target}_fuzz.cpp replay_main.cpp)
    set(program fuzz_replay_${target})
    if(UAVSIM_BUILD_TESTS)
      add_test(NAME fuzz.replay_${target}
        COMMAND ${program} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
    endif()
  endif()
  target_link_libraries(${program} PRIVATE ${uavsim_fuzz_libs_${target}} uavsim_options)
endforeach()
