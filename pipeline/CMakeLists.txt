# pipeline: the task graph (stages, owners, hand-off types) and the step functions that
# terrastatd and `terrastat replay` share. OS-free: no sockets, files, threads or clocks.
# Above sched (its lock-free rings and triple buffer) and hal (decoders, INS gate, pose
# history); below config, firmware and tools.
file(GLOB TERRASTAT_PIPELINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(terrastat_pipeline STATIC ${TERRASTAT_PIPELINE_SOURCES})
terrastat_target(terrastat_pipeline)
target_link_libraries(terrastat_pipeline PUBLIC terrastat_core terrastat_sched
                      terrastat_hal_velodyne terrastat_hal_ins)
