# terrastat ingest (tools/io readers, docs/point-clouds.md) on the built binary: each cloud
# and pose format against the .tsq path on the same points, bad inputs, a negative
# control; and `replay --pcap` on a gzip-compressed capture against the plain one.
terrastat_add_test(io_tests SOURCES ingest_test.cpp ingest_bad_input_test.cpp pcap_gz_test.cpp ingest_drive.cpp io_fixture.cpp ${PROJECT_SOURCE_DIR}/test/cli/cli_driver.cpp
                   LIBS terrastat_io terrastat_sim terrastat_hal_storage PkgConfig::ZLIB
                   LABELS "cli;io;exec" TIMEOUT 300)
target_compile_definitions(io_tests PRIVATE TERRASTAT_BINARY="$<TARGET_FILE:terrastat>")
add_dependencies(io_tests terrastat)
