# Tests that need a real kernel with SocketCAN, gpio-sim and a second 8250 UART. They are
# built like every test but never run on the host: each ctest test boots the bench VM
# (tools/benchvm/run.sh), runs one binary there against the guest kernel and takes its exit
# code. The fixture test vm_image builds (or finds cached) the VM first. Label: vm.
set(TERRASTAT_BENCHVM_DIR ${PROJECT_SOURCE_DIR}/tools/benchvm)
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "aarch64|arm64")
  set(TERRASTAT_BENCHVM_ARCH arm64)
else()
  set(TERRASTAT_BENCHVM_ARCH amd64)
endif()

add_library(terrastat_vm_support STATIC vm_support.cpp tbf_qdisc.cpp)
terrastat_target(terrastat_vm_support)
target_link_libraries(terrastat_vm_support PUBLIC terrastat_core)
# `terrastat can-record` as the tests' bus recorder (no can-utils: either guest). Users
# depend on the terrastat target and get its path as TERRASTAT_BINARY.
add_library(terrastat_vm_recorder STATIC can_record_process.cpp)
terrastat_target(terrastat_vm_recorder)
target_link_libraries(terrastat_vm_recorder PUBLIC terrastat_vm_support terrastat_hal_can)

add_test(NAME vm_image COMMAND ${TERRASTAT_BENCHVM_DIR}/build.sh)
set_tests_properties(vm_image PROPERTIES
  LABELS vm FIXTURES_SETUP benchvm TIMEOUT 900
  ENVIRONMENT "TERRASTAT_BENCHVM_ARCH=${TERRASTAT_BENCHVM_ARCH}")

# terrastat_add_vm_test(<name> SOURCES ... LIBS ...)
function(terrastat_add_vm_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${PROJECT_SOURCE_DIR}/test/support/alloc_counter.cpp)
  terrastat_target(${name})
  target_link_libraries(${name} PRIVATE terrastat_catch_main terrastat_test_support
                                        terrastat_vm_support ${T_LIBS})
  add_test(NAME ${name} COMMAND ${TERRASTAT_BENCHVM_DIR}/run.sh --timeout 240 --
                                $<TARGET_FILE:${name}> --use-colour no)
  set_tests_properties(${name} PROPERTIES
    LABELS vm FIXTURES_REQUIRED benchvm TIMEOUT 300
    ENVIRONMENT "TERRASTAT_BENCHVM_ARCH=${TERRASTAT_BENCHVM_ARCH}")
endfunction()

terrastat_add_vm_test(vm_can_tests SOURCES vm_can_test.cpp LIBS terrastat_hal_can)
terrastat_add_vm_test(vm_gpio_tests SOURCES vm_gpio_test.cpp LIBS terrastat_hal_gpio)
terrastat_add_vm_test(vm_uart_tests SOURCES vm_uart_test.cpp LIBS terrastat_hal_serial)
# can-utils from the host root only run in the x86-64 guest.
if(TERRASTAT_BENCHVM_ARCH STREQUAL "amd64")
  terrastat_add_vm_test(vm_canutils_tests SOURCES vm_canutils_test.cpp LIBS terrastat_hal_can)
endif()
# terrastat can-record on vcan0: exact frames, stamps, drops, stop, bad cases; beside
# can-utils' candump where the guest can run it (x86-64).
terrastat_add_vm_test(vm_can_record_tests SOURCES vm_can_record_test.cpp
                      LIBS terrastat_vm_recorder terrastat_hal_can)
target_compile_definitions(vm_can_record_tests PRIVATE TERRASTAT_BINARY="$<TARGET_FILE:terrastat>"
                           $<$<STREQUAL:${TERRASTAT_BENCHVM_ARCH},amd64>:TERRASTAT_CANDUMP_REFERENCE>)
add_dependencies(vm_can_record_tests terrastat)
terrastat_add_vm_test(vm_cancost_tests SOURCES vm_cancost_test.cpp
                      LIBS terrastat_vm_recorder terrastat_hal_can terrastat_cancost
                           terrastat_cancost_rx terrastat_core)
target_compile_definitions(vm_cancost_tests PRIVATE TERRASTAT_BINARY="$<TARGET_FILE:terrastat>")
add_dependencies(vm_cancost_tests terrastat)
# terrastatd's INS-over-CAN source on vcan0 (firmware/live_can_ins.hpp).
terrastat_add_vm_test(vm_firmware_can_ins_tests SOURCES vm_firmware_can_ins_test.cpp
                      LIBS terrastat_firmware)
# terrastat ins --can on vcan0 (tools/terrastat/live_can_ins.hpp), frames from the encoder.
# It runs the terrastat binary through popen(3), i.e. /bin/sh of the chroot: the host's
# x86-64 shell, which the arm64 guest cannot execute (popen returns null there).
if(TERRASTAT_BENCHVM_ARCH STREQUAL "amd64")
  terrastat_add_vm_test(vm_cli_ins_can_tests SOURCES vm_cli_ins_can_test.cpp
                        LIBS terrastat_hal_can terrastat_hal_ins terrastat_pipeline
                             terrastat_hal_velodyne)
  target_compile_definitions(vm_cli_ins_can_tests
                             PRIVATE TERRASTAT_BINARY="$<TARGET_FILE:terrastat>")
  add_dependencies(vm_cli_ins_can_tests terrastat)
endif()

# The HIL bench (docs/hil.md): terrastatd live in the VM on vcan0, the UART, loopback UDP and
# gpio-sim, against its own offline replay. hil_drive writes the drive on the host first
# (hil_run.sh), then one boot runs every scenario of vm_hil_tests.
add_executable(hil_drive hil_drive.cpp)
terrastat_target(hil_drive)
target_link_libraries(hil_drive PRIVATE terrastat_sim)
add_executable(vm_hil_tests vm_hil_test.cpp vm_hil_live_test.cpp vm_hil_ins_faults_test.cpp
                            vm_hil_network_test.cpp vm_hil_ins_silence_test.cpp
                            hil_rig.cpp hil_feeders.cpp hil_bus.cpp hil_platform.cpp
                            hil_ins_fault_run.cpp hil_live_faults.cpp hil_live_checks.cpp
                            hil_live_offline.cpp
                            ${PROJECT_SOURCE_DIR}/test/support/alloc_counter.cpp)
terrastat_target(vm_hil_tests)
target_link_libraries(vm_hil_tests PRIVATE terrastat_catch_main terrastat_test_support
                      terrastat_vm_support terrastat_vm_recorder terrastat_hal_can terrastat_hal_gpio terrastat_hal_serial
                      terrastat_hal_velodyne terrastat_hal_replay terrastat_cancost_rx
                      terrastat_cancost terrastat_pipeline)
target_compile_definitions(vm_hil_tests PRIVATE
  TERRASTAT_DEFAULT_CONFIG="${PROJECT_SOURCE_DIR}/config/terrastat.toml"
  TERRASTATD_PATH="$<TARGET_FILE:terrastatd>" TERRASTAT_BINARY="$<TARGET_FILE:terrastat>")
add_dependencies(vm_hil_tests terrastatd terrastat hil_drive)
add_test(NAME vm_hil_tests
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hil_run.sh $<TARGET_FILE:hil_drive>
                 $<TARGET_FILE:vm_hil_tests> ${TERRASTAT_BENCHVM_DIR})
# The drive is written on the build host. A cross build: by a native hil_drive where one is
# built (TERRASTAT_HIL_HOST_DRIVE, the aarch64 preset names the release build's), else by its
# own through the emulator (hil_run.sh).
list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " TERRASTAT_HIL_DRIVE_EMULATOR)
set(TERRASTAT_HIL_HOST_DRIVE "" CACHE FILEPATH
    "A native hil_drive for a cross build's HIL (the emulated one takes minutes)")
set_tests_properties(vm_hil_tests PROPERTIES
  LABELS vm FIXTURES_REQUIRED benchvm TIMEOUT 480 RUN_SERIAL TRUE
  ENVIRONMENT "TERRASTAT_BENCHVM_ARCH=${TERRASTAT_BENCHVM_ARCH};TERRASTAT_HIL_DRIVE_EMULATOR=${TERRASTAT_HIL_DRIVE_EMULATOR};TERRASTAT_HIL_HOST_DRIVE=${TERRASTAT_HIL_HOST_DRIVE}")
# On by default (the vm stage): every check that depends on the platform's speed is gated
# on a probe measured during the run and reported undecidable where the emulated guest
# cannot decide it; the behaviour checks hold on any platform (docs/hil.md). About 1.5-4 min
# of VM time on the loaded 2-core host, in either guest (the bus is recorded by terrastat
# can-record, no can-utils). -DTERRASTAT_HIL=OFF leaves it out: the presets run it in the
# release (x86-64) and aarch64 (arm64 guest) stages; not under ASan or TSan, where the
# emulated guest is several times slower again (CMakePresets.json).
option(TERRASTAT_HIL "run the HIL bench test vm_hil_tests in ctest" ON)
if(NOT TERRASTAT_HIL)
  set_tests_properties(vm_hil_tests PROPERTIES DISABLED TRUE)
endif()
