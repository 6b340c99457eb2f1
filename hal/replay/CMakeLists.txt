# Replay inputs: a Velodyne capture and a NovAtel stream loaded into memory at start-up with
# their time indexes, then handed out by time on the real-time path (no file I/O there).
add_library(terrastat_hal_replay STATIC replay_feed.cpp)
terrastat_target(terrastat_hal_replay)
target_link_libraries(terrastat_hal_replay PUBLIC terrastat_core terrastat_hal_velodyne
                      terrastat_hal_ins)
