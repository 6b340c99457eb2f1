# Velodyne HAL tests. velodyne_test: closed forms, synthetic packets, pcap files.
# velodyne_data_test: the real captures and the other decoders' expectations (label data).
# The loopback-UDP tests are separate and labelled `udp`: the receiver requires kernel
# receive timestamps (SO_TIMESTAMPNS), which qemu-user does not implement, so the aarch64
# qemu-user stage leaves them out.
terrastat_add_test(velodyne_data_test DATA
  SOURCES veloview_test.cpp nebula_test.cpp nebula_vlp32_test.cpp calibration_data_test.cpp
          azimuth_model_data_test.cpp
          mrpt_test.cpp capture_support.cpp
  LIBS terrastat_hal_velodyne Threads::Threads
  LABELS velodyne)
terrastat_add_test(velodyne_test
  SOURCES decoder_test.cpp encoder_roundtrip_test.cpp encoder_hdl64e_test.cpp position_test.cpp assembler_test.cpp
          handoff_test.cpp pcap_reader_test.cpp calibration_test.cpp
  LIBS terrastat_hal_velodyne Threads::Threads PkgConfig::ZLIB
  LABELS velodyne)
terrastat_add_test(velodyne_udp_test SOURCES receiver_test.cpp
  LIBS terrastat_hal_velodyne Threads::Threads
  LABELS "velodyne;udp")
terrastat_add_test(velodyne_udp_data_test DATA SOURCES replay_test.cpp capture_support.cpp
  LIBS terrastat_hal_velodyne Threads::Threads
  LABELS "velodyne;udp")
