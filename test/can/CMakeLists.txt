# Host-side tests of the SocketCAN wrapper; traffic on a real kernel is in test/vm.
terrastat_add_test(can_tests
  SOURCES socketcan_codec_test.cpp socketcan_host_test.cpp
  LIBS terrastat_hal_can
  LABELS can)
