# The simulator: scenes with ground truth, a spinning multi-beam lidar, a drive, and the
# point/pose sequence files that replays read.
add_library(terrastat_sim STATIC scene.cpp lidar_sim.cpp sequence_file.cpp drive.cpp replay.cpp)
terrastat_target(terrastat_sim)
target_link_libraries(terrastat_sim PUBLIC terrastat_core PRIVATE terrastat_hal_storage)
