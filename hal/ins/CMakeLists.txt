# INS HAL: NovAtel SPAN parsing, encoding, pose model and time base (OS-free), plus the
# NMEA 2000 / NovAtel CAN codec on byte buffers. Serial transport lives in hal/serial.
file(GLOB TERRASTAT_HAL_INS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(terrastat_hal_ins STATIC ${TERRASTAT_HAL_INS_SOURCES})
terrastat_target(terrastat_hal_ins)
# NMEA 2000 fast packets arrive as SocketCAN frames: the one sideways edge in hal/, declared.
target_link_libraries(terrastat_hal_ins PUBLIC terrastat_core terrastat_hal_can)
