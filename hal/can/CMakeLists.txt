# SocketCAN: CAN_RAW sockets (classic and FD frames, filters, error frames), non-blocking;
# the cost-cell transmitter and candump logs on top of it.
add_library(terrastat_hal_can STATIC can_status.cpp socketcan_codec.cpp socketcan.cpp
                                     candump_log.cpp cost_transmitter.cpp)
terrastat_target(terrastat_hal_can)
target_link_libraries(terrastat_hal_can PUBLIC terrastat_core terrastat_cancost)
