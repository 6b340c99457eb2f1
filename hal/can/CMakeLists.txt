# SocketCAN: CAN_RAW sockets (classic and FD frames, filters, error frames), non-blocking.
add_library(terrastat_hal_can STATIC can_status.cpp socketcan_codec.cpp socketcan.cpp)
terrastat_target(terrastat_hal_can)
target_link_libraries(terrastat_hal_can PUBLIC terrastat_core)
