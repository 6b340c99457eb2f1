terrastat_add_test(velodyne_data_test DATA
  SOURCES veloview_test.cpp nebula_test.cpp capture_support.cpp
  LIBS terrastat_hal_velodyne
  LABELS velodyne)
