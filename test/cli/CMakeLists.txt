# The command-line rule (docs/cli.md) on the built `terrastat` binary: a table per command
# over the bad-input classes. cli_data_tests adds the real captures (label data).
terrastat_add_test(cli_tests SOURCES cli_test.cpp render_options_test.cpp cli_fixture.cpp cli_driver.cpp LABELS "cli;exec"
                   TIMEOUT 300)
terrastat_add_test(cli_data_tests DATA SOURCES cli_data_test.cpp ins_capture_data_test.cpp cli_fixture.cpp
                   cli_driver.cpp LIBS PkgConfig::ZLIB
                   LABELS "cli;exec" TIMEOUT 300)
foreach(t cli_tests cli_data_tests)
  target_compile_definitions(${t} PRIVATE TERRASTAT_BINARY="$<TARGET_FILE:terrastat>")
  add_dependencies(${t} terrastat)
endforeach()
# Bash completion: every command and every option its --help names is completed, from the
# script the build generated (and installs).
add_test(NAME cli_completion
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh $<TARGET_FILE:terrastat>
                 $<TARGET_FILE_DIR:terrastat>/terrastat.bash-completion)
set_tests_properties(cli_completion PROPERTIES LABELS "cli;exec" TIMEOUT 60)
# decode --live on localhost UDP sockets (no sensor, no VM).
terrastat_add_test(live_decode_tests SOURCES live_decode_test.cpp LIBS terrastat_hal
                   LABELS "cli;exec" TIMEOUT 60)
target_compile_definitions(live_decode_tests PRIVATE TERRASTAT_BINARY="$<TARGET_FILE:terrastat>")
add_dependencies(live_decode_tests terrastat)
# ins --serial on a pseudo-terminal (label pty: real termios rates, left out under qemu-user).
terrastat_add_test(live_ins_tests SOURCES live_ins_test.cpp LIBS terrastat_hal_ins
                   LABELS "cli;exec;pty" TIMEOUT 60)
target_compile_definitions(live_ins_tests PRIVATE TERRASTAT_BINARY="$<TARGET_FILE:terrastat>")
add_dependencies(live_ins_tests terrastat)
# ins --can without a socket: the summary of frames from the repository's INS CAN encoder.
terrastat_add_test(can_ins_watch_tests SOURCES can_ins_watch_test.cpp
                   ${PROJECT_SOURCE_DIR}/tools/terrastat/can_ins_watch.cpp
                   LIBS terrastat_hal_ins terrastat_pipeline terrastat_hal_velodyne
                   LABELS "cli;can" TIMEOUT 60)
# The memory report's figures against the bytes the real constructors allocate.
terrastat_add_test(memory_check_tests SOURCES memory_check_test.cpp
                   ${PROJECT_SOURCE_DIR}/tools/terrastat/memory_check.cpp
                   LIBS terrastat_tools_libs LABELS "cli" TIMEOUT 60)
