# libFuzzer targets: test/fuzz/<area>_fuzz.cpp, each defining LLVMFuzzerTestOneInput.
# Built only in the `fuzz` preset (clang, -fsanitize=fuzzer,address,undefined); each runs
# as a ctest test for a short fixed time with a fixed seed, so CI exercises it every run.
if(NOT TERRASTAT_FUZZ)
  return()
endif()
file(GLOB TERRASTAT_FUZZ_TARGETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cpp)
# Eight targets: 12 s each keeps the test command's fuzz stage under two minutes; the long
# runs (docs/fuzzing.md) go through tools/scripts/fuzz.sh with real seed corpora.
set(TERRASTAT_FUZZ_SECONDS 12 CACHE STRING "Seconds each fuzz target runs under ctest")
foreach(src IN LISTS TERRASTAT_FUZZ_TARGETS)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  terrastat_target(${name})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE terrastat_core terrastat_hal terrastat_config
                        terrastat_sched terrastat_sim)
  # Crash inputs go to the build folder, never into the source tree.
  add_test(NAME ${name} COMMAND ${name} -seed=1 -max_total_time=${TERRASTAT_FUZZ_SECONDS}
                                -print_final_stats=1 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/)
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300
    ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0;OPENBLAS_NUM_THREADS=1")
endforeach()
