terrastat_add_test(storage_tests SOURCES atomic_file_test.cpp file_tile_store_test.cpp
                   file_tile_store_kill_test.cpp stale_temporaries_test.cpp destination_test.cpp
                   LIBS terrastat_hal_storage LABELS storage)
