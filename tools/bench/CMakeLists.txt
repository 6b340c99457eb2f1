# Benchmarks: one binary per area, bench_<area>.cpp, printing `name: value unit` lines.
# They are not tests: ctest never runs them.
if(TERRASTAT_BUILD_BENCH)
  file(GLOB TERRASTAT_BENCHES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
  foreach(src IN LISTS TERRASTAT_BENCHES)
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    terrastat_target(${name})
    target_link_libraries(${name} PRIVATE terrastat_tools_libs)
  endforeach()
  # bench_firmware measures terrastatd's own code: the one tools -> firmware edge.
  if(TARGET bench_firmware)
    target_sources(bench_firmware PRIVATE busy_cpus.cpp drive_input.cpp threaded_figures.cpp)
    target_link_libraries(bench_firmware PRIVATE terrastat_firmware)
    target_compile_definitions(bench_firmware PRIVATE
      TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml")
  endif()
endif()
