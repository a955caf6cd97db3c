# Instrumented builds, each in a build folder of its own (docs/testing.md, "Sanitizers" and
# "Fuzzing"). Any report ends the process: -fno-sanitize-recover makes UBSan's findings fatal as
# ASan's are.
option(UAVSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (scripts/test --sanitize)" OFF)
option(UAVSIM_FUZZ "Build the libFuzzer targets of fuzz/ with clang, the tree instrumented (scripts/fuzz)" OFF)
set(uavsim_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
if(UAVSIM_SANITIZE)
  add_compile_options(${uavsim_sanitizers})
  add_link_options(-fsanitize=address,undefined)
endif()
if(UAVSIM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UAVSIM_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(${uavsim_sanitizers} -fsanitize=fuzzer-no-link)
  add_link_options(-fsanitize=address,undefined)
endif()
