terrastat_add_test(velodyne_data_test DATA
  SOURCES veloview_test.cpp nebula_test.cpp nebula_vlp32_test.cpp calibration_data_test.cpp mrpt_test.cpp capture_support.cpp
  LIBS terrastat_hal_velodyne
  LABELS velodyne)
terrastat_add_test(velodyne_test
  SOURCES decoder_test.cpp encoder_roundtrip_test.cpp position_test.cpp assembler_test.cpp
  LIBS terrastat_hal_velodyne
  LABELS velodyne)
