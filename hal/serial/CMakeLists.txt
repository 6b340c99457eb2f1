# Serial ports in raw termios mode (Linux): used by the INS on a UART, later by any other
# serial sensor. No dependency beyond libc and core's types.
add_library(terrastat_hal_serial STATIC serial_port.cpp)
terrastat_target(terrastat_hal_serial)
target_link_libraries(terrastat_hal_serial PUBLIC terrastat_core)
