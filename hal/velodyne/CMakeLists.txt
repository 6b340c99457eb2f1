# Velodyne HAL: OS-free decoder/calibration/time/assembly, plus the Linux receiver,
# replayer and libpcap capture reader.
add_library(terrastat_hal_velodyne STATIC
  model.cpp calibration.cpp calibration_xml.cpp calibration_yaml.cpp firing_table.cpp
  decoder.cpp decoder_block.cpp decoder_fast.cpp position_packet.cpp scan_assembler.cpp encoder.cpp)
terrastat_target(terrastat_hal_velodyne)
target_link_libraries(terrastat_hal_velodyne PUBLIC terrastat_core)
target_sources(terrastat_hal_velodyne PRIVATE pcap_reader.cpp udp_receiver.cpp replayer.cpp
                                             capture_decoder.cpp)
target_link_libraries(terrastat_hal_velodyne PRIVATE PkgConfig::LIBPCAP PkgConfig::ZLIB)
