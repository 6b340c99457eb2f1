file(GLOB TERRASTAT_INS_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_unit_test.cpp)
file(GLOB TERRASTAT_INS_DATA_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_data_test.cpp)
# The pty test sets real termios baud rates, which qemu-user does not translate (921600
# does not read back): it is its own test, labelled `pty`, so the aarch64 qemu-user stage
# can leave it out; on aarch64 the same serial code runs on a real 8250 UART in the arm64
# bench VM (vm_uart_tests).
list(REMOVE_ITEM TERRASTAT_INS_UNIT_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/serial_unit_test.cpp)

add_library(terrastat_ins_test_support STATIC census.cpp pcap_stream.cpp sample_stream.cpp
            serial_feed.cpp)
terrastat_target(terrastat_ins_test_support)
target_link_libraries(terrastat_ins_test_support PUBLIC terrastat_hal_ins terrastat_hal_serial
                      PkgConfig::LIBPCAP)

terrastat_add_test(ins_tests SOURCES ${TERRASTAT_INS_UNIT_TESTS}
                   LIBS terrastat_ins_test_support terrastat_hal_ins LABELS ins)
terrastat_add_test(ins_data_tests SOURCES ${TERRASTAT_INS_DATA_TESTS}
                   LIBS terrastat_ins_test_support terrastat_hal_ins LABELS ins DATA)
terrastat_add_test(ins_serial_tests SOURCES serial_unit_test.cpp
                   LIBS terrastat_ins_test_support terrastat_hal_serial LABELS "ins;pty")
