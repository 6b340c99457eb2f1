add_library(terrastat_hal_storage STATIC atomic_file.cpp destination.cpp file_source.cpp
                                         file_ops.cpp file_tile_store.cpp stale_temporaries.cpp
                                         write_file.cpp)
terrastat_target(terrastat_hal_storage)
target_link_libraries(terrastat_hal_storage PUBLIC terrastat_core)
