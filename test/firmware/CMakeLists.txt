# Label `exec`: the test starts the product's executables as processes. The qemu-aarch64
# stage leaves these out: without binfmt_misc a spawned aarch64 binary cannot be exec'd
# there, and terrastatd's threads hang under this qemu-user (test/support/test_thread.hpp).
# What they check (exit codes, signals, files) is architecture-independent; they run in the
# release and ASan stages, and the arm64 bench VM runs the vm tests natively.
terrastat_add_test(firmware_tests
                   SOURCES firmware_replay_test.cpp global_stage_test.cpp cost_quantise_test.cpp
                           snapshot_cells_test.cpp
                           pipeline_finish_test.cpp
                           live_can_ins_test.cpp can_publisher_test.cpp packet_order_test.cpp
                           wire_fixture.cpp
                   LIBS terrastat_firmware terrastat_sim terrastat_cancost_rx LABELS firmware
                   TIMEOUT 300)
target_compile_definitions(firmware_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml")
terrastat_add_test(firmware_process_tests
                   SOURCES shutdown_test.cpp kill_restart_test.cpp wire_fixture.cpp
                   LIBS terrastat_firmware terrastat_sim LABELS "firmware;exec" TIMEOUT 300)
target_compile_definitions(firmware_process_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml"
  TERRASTATD_PATH="$<TARGET_FILE:terrastatd>")
add_dependencies(firmware_process_tests terrastatd)
# The reference hash holds in every build checked against it: x86-64-v3 and aarch64, optimised,
# Debug and sanitizer builds alike, since FMA contraction is off
# (toolchains/cmake/TerrastatCpuLevel.cmake). Only a baseline x86-64 build on request is left
# out (not verified against the reference).
if(NOT TERRASTAT_CPU_LEVEL STREQUAL "x86-64")
  target_compile_definitions(firmware_tests PRIVATE TERRASTAT_FP_REFERENCE=1)
endif()

terrastat_add_test(firmware_rt_tests
                   SOURCES threaded_replay_test.cpp wire_fixture.cpp
                   LIBS terrastat_firmware terrastat_sim LABELS "firmware;rt" TIMEOUT 300)
target_compile_definitions(firmware_rt_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml")
set_tests_properties(firmware_rt_tests PROPERTIES RUN_SERIAL TRUE)
# Label `rt` (this and firmware_notify_rt_tests): real-time timing at 1x, so the qemu-aarch64
# stage leaves them out too (emulated jobs run many times their budgets); the arm64 target's
# timing belongs to the bench VM and the ECU.
# Under the sanitizers mlockall is refused (shadow memory) and jobs run several times slower:
# the real-time assertions are meaningful in the optimised builds only.
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set_tests_properties(firmware_rt_tests PROPERTIES DISABLED TRUE)
endif()

# The CAN cost output end to end: terrastatd's candump log decoded by the protocol's receiver.
add_test(NAME firmware_can_log
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can_log_test.sh $<TARGET_FILE:terrastat>
                 $<TARGET_FILE:terrastatd> ${PROJECT_SOURCE_DIR}/config/terrastat.toml)
set_tests_properties(firmware_can_log PROPERTIES LABELS "firmware;exec" TIMEOUT 300)

# Live mode as a process: loopback UDP and a pseudo-terminal (labels udp and pty, which the
# qemu-aarch64 stage leaves out); serial, as it binds ports and paces at 1x.
terrastat_add_test(firmware_live_tests
                   SOURCES live_test.cpp live_rig.cpp
                   LIBS terrastat_firmware terrastat_sim terrastat_cancost_rx LABELS "firmware;udp;pty"
                   TIMEOUT 300)
target_compile_definitions(firmware_live_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml"
  TERRASTATD_PATH="$<TARGET_FILE:terrastatd>")
add_dependencies(firmware_live_tests terrastatd)
set_tests_properties(firmware_live_tests PROPERTIES RUN_SERIAL TRUE)

# --check-config refuses bad [lidar] addresses, ports and interface names (exit 2).
add_test(NAME firmware_check_config
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_config_test.sh $<TARGET_FILE:terrastatd>
                 ${PROJECT_SOURCE_DIR}/config/terrastat.toml)
set_tests_properties(firmware_check_config PROPERTIES LABELS "firmware;exec" TIMEOUT 60)

# A configuration too large for the machine (made small with prlimit) is refused at start-up
# with its memory plan, exit 1, nothing left behind; the shipped one runs under the same limit.
# Not under the sanitizers: their shadow memory needs terabytes of address space, so no
# sanitized binary starts under an RLIMIT_AS (the plan's figures are checked there too, by
# memory_check_tests).
if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  add_test(NAME firmware_memory_plan
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory_plan_test.sh $<TARGET_FILE:terrastat>
                   $<TARGET_FILE:terrastatd> ${PROJECT_SOURCE_DIR}/config/terrastat.toml)
  set_tests_properties(firmware_memory_plan PROPERTIES LABELS "firmware;exec" TIMEOUT 120)
endif()

# systemd readiness and watchdog (firmware/sd_notify.hpp, watchdog_gate.hpp): unit checks and
# terrastatd under a fake systemd (a unix datagram socket named in NOTIFY_SOCKET).
terrastat_add_test(firmware_notify_tests
                   SOURCES notify_test.cpp wire_fixture.cpp
                   LIBS terrastat_firmware terrastat_sim LABELS "firmware;notify;exec" TIMEOUT 120)
target_compile_definitions(firmware_notify_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml"
  TERRASTATD_PATH="$<TARGET_FILE:terrastatd>")
add_dependencies(firmware_notify_tests terrastatd)

# The watchdog gate against a stuck task on the threaded executive: real-time timing, so its
# own executable, run serially and left out under the sanitizers (as firmware_rt_tests).
terrastat_add_test(firmware_notify_rt_tests
                   SOURCES notify_stuck_test.cpp wire_fixture.cpp
                   LIBS terrastat_firmware terrastat_sim LABELS "firmware;notify;rt" TIMEOUT 120)
target_compile_definitions(firmware_notify_rt_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml")
set_tests_properties(firmware_notify_rt_tests PROPERTIES RUN_SERIAL TRUE)
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set_tests_properties(firmware_notify_rt_tests PROPERTIES DISABLED TRUE)
endif()

# An HDL-64E from the configuration alone: [lidar] calibration (a file beside the
# configuration) and return_mode, on a simulated dual-return capture (issue 10).
add_test(NAME firmware_hdl64e_config
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hdl64e_config_test.sh $<TARGET_FILE:terrastat>
                 $<TARGET_FILE:terrastatd> ${PROJECT_SOURCE_DIR}/config/terrastat.toml)
set_tests_properties(firmware_hdl64e_config PROPERTIES LABELS "firmware;exec" TIMEOUT 120)
