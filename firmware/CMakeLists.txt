# firmware: the executable that wires the tasks, HAL and maps together.
file(GLOB TERRASTAT_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(TERRASTAT_FIRMWARE_SOURCES)
  add_executable(terrastatd ${TERRASTAT_FIRMWARE_SOURCES})
  terrastat_target(terrastatd)
  target_link_libraries(terrastatd PRIVATE terrastat_core terrastat_sched)
endif()
