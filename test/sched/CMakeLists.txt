# sched: lock-free primitives, release logic, virtual clock, RTA and audit log run in one
# single-process executable; the threaded executive (real clocks, real threads, the
# zero-allocation run) in another, so its timing-sensitive runs stay apart.
set(SCHED_UNIT_TESTS
  spsc_ring_test.cpp triple_buffer_test.cpp histogram_test.cpp task_table_test.cpp
  virtual_executive_test.cpp rta_test.cpp audit_log_test.cpp audit_analysis_test.cpp
  task_watch_test.cpp
  determinism_test.cpp)
terrastat_add_test(sched_tests SOURCES ${SCHED_UNIT_TESTS} LIBS terrastat_sched LABELS sched)
terrastat_add_test(sched_rt_tests SOURCES executive_test.cpp executive_monitor_test.cpp LIBS terrastat_sched LABELS sched
                   TIMEOUT 120)
