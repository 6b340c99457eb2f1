# firmware: terrastatd, which runs the pipeline's stages (pipeline/) as executive tasks.
# terrastat_firmware holds everything but main() so that the tests drive the same code.
# The binary links the counting allocator of test/support so that it can report the
# allocations made after "init complete" (there must be none on the task paths).
file(GLOB TERRASTAT_FIRMWARE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM TERRASTAT_FIRMWARE_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
add_library(terrastat_firmware STATIC ${TERRASTAT_FIRMWARE_SOURCES})
terrastat_target(terrastat_firmware)
target_link_libraries(terrastat_firmware PUBLIC terrastat_pipeline terrastat_config
                      terrastat_sched terrastat_hal_replay terrastat_hal_storage terrastat_cancost
                      terrastat_hal_can terrastat_hal_gpio terrastat_hal_velodyne terrastat_hal_serial
                      terrastat_hal_ins Threads::Threads)

add_executable(terrastatd main.cpp ${PROJECT_SOURCE_DIR}/test/support/alloc_counter.cpp)
terrastat_target(terrastatd)
terrastat_layer_root(test/support test_support_root)
target_include_directories(terrastatd PRIVATE ${test_support_root})
target_compile_definitions(terrastatd PRIVATE TERRASTAT_VERSION="${PROJECT_VERSION}")
target_link_libraries(terrastatd PRIVATE terrastat_firmware)
