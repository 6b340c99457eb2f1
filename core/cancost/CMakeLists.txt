# The CAN cost-cell protocol (docs/can-protocol.md). Two targets, both OS-free:
#  terrastat_cancost     the encoder: region sampling, quantisation, frame layouts, E2E,
#                        bus-time budget (core layer: no sockets, files, threads or clocks)
#  terrastat_cancost_rx  the vehicle controller's receiver: freestanding C++ (no heap, no
#                        exceptions, no RTTI, no library of ours), buffers sized by the DBC
# wire/ holds the freestanding header-only layout, E2E and CRC code both compile.
add_library(terrastat_cancost STATIC bus_time.cpp can_output_config.cpp quantise.cpp
                                     region.cpp cost_encoder.cpp)
terrastat_target(terrastat_cancost)

add_library(terrastat_cancost_rx STATIC rx/cost_receiver.cpp)
target_link_libraries(terrastat_cancost_rx PRIVATE terrastat_warnings)
target_include_directories(terrastat_cancost_rx PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_options(terrastat_cancost_rx PRIVATE -ffreestanding -fno-exceptions -fno-rtti)
