# sched: lock-free primitives, release logic, virtual clock, RTA and audit log run in one
# single-process executable; the threaded executive (real clocks, real threads, the
# zero-allocation run) in another, so its timing-sensitive runs stay apart.
set(SCHED_UNIT_TESTS
  spsc_ring_test.cpp triple_buffer_test.cpp histogram_test.cpp task_table_test.cpp
  virtual_executive_test.cpp rta_test.cpp audit_log_test.cpp audit_analysis_test.cpp
  task_watch_test.cpp
  determinism_test.cpp)
terrastat_add_test(sched_tests SOURCES ${SCHED_UNIT_TESTS} LIBS terrastat_sched LABELS sched)
terrastat_add_test(sched_rt_tests SOURCES executive_test.cpp executive_monitor_test.cpp
                   worker_thread_test.cpp LIBS terrastat_sched LABELS sched
                   TIMEOUT 120)

# Every binary is linked with -z now and -z relro (toolchains/cmake/TerrastatLinking.cmake).
# Checked on the executive's test binary and the CLI; the negative control is a probe
# linked lazily without RELRO, which the same check must reject.
find_program(TERRASTAT_READELF NAMES ${CMAKE_READELF} readelf)
if(TERRASTAT_READELF)
  add_executable(link_flags_lazy_probe link_flags_probe.cpp)
  target_link_options(link_flags_lazy_probe PRIVATE LINKER:-z,lazy LINKER:-z,norelro)
  set(_check ${CMAKE_CURRENT_SOURCE_DIR}/check_link_flags.cmake)
  add_test(NAME link_flags_sched_rt_tests COMMAND ${CMAKE_COMMAND} -DREADELF=${TERRASTAT_READELF}
           -DBINARY=$<TARGET_FILE:sched_rt_tests> -P ${_check})
  add_test(NAME link_flags_negative_control COMMAND ${CMAKE_COMMAND}
           -DREADELF=${TERRASTAT_READELF} -DBINARY=$<TARGET_FILE:link_flags_lazy_probe> -P ${_check})
  set_tests_properties(link_flags_negative_control PROPERTIES WILL_FAIL TRUE)
  set(_link_tests link_flags_sched_rt_tests link_flags_negative_control)
  if(TARGET terrastat)
    add_test(NAME link_flags_terrastat COMMAND ${CMAKE_COMMAND} -DREADELF=${TERRASTAT_READELF}
             -DBINARY=$<TARGET_FILE:terrastat> -P ${_check})
    list(APPEND _link_tests link_flags_terrastat)
  endif()
  set_tests_properties(${_link_tests} PROPERTIES LABELS link)
endif()

# terrastat audit end to end on logs written by the fixture tool (exit codes, messages,
# path sanitising, atomic PNGs). Needs the CLI, so it is not in the `sched` label that the
# TSan build runs with only the sched test binaries.
if(TARGET terrastat)
  add_executable(audit_cli_fixtures audit_cli_fixtures.cpp)
  terrastat_target(audit_cli_fixtures)
  target_link_libraries(audit_cli_fixtures PRIVATE terrastat_sched)
  add_test(NAME audit_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/audit_cli_test.sh
           $<TARGET_FILE:terrastat> $<TARGET_FILE:audit_cli_fixtures>
           ${CMAKE_CURRENT_BINARY_DIR}/audit_cli_work)
  set_tests_properties(audit_cli PROPERTIES LABELS "cli;audit;exec" TIMEOUT 60)
endif()
