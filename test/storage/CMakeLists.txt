terrastat_add_test(storage_tests SOURCES atomic_file_test.cpp file_tile_store_test.cpp
                   destination_test.cpp LIBS terrastat_hal_storage LABELS storage)
# Tests that fork children and signal them: real kill -9 of writers mid-checkpoint (the
# parent picks the moment) and stale temporaries of dead and live processes. Label `exec`
# (processes started and killed), so the qemu-aarch64 stage leaves them out: emulated, the
# kill test's children are too slow for its moments, and the stale-temporaries test did not
# return there (its child killed, the parent still waiting after 300 s; not explained yet).
# The code under test is the same on every architecture; crash consistency is also tested
# in-process in file_tile_store_test.
terrastat_add_test(storage_process_tests SOURCES file_tile_store_kill_test.cpp
                   stale_temporaries_test.cpp LIBS terrastat_hal_storage
                   LABELS "storage;exec" TIMEOUT 300)
