# The simulator: scenes with ground truth, a spinning multi-beam lidar, a drive, and the
# point/pose sequence files that replays read; the world simulator (worlds as TOML files,
# real sensor geometries, INS error models, ground truth per cell); the wire-format writer.
add_library(terrastat_sim STATIC scene.cpp lidar_sim.cpp sequence_file.cpp drive.cpp replay.cpp
                                 wire_writer.cpp world.cpp world_file.cpp world_drive.cpp
                                 sensor_model.cpp ground_truth.cpp)
terrastat_target(terrastat_sim)
target_link_libraries(terrastat_sim PUBLIC terrastat_core terrastat_pipeline terrastat_hal_replay
                      terrastat_hal_velodyne terrastat_hal_ins PRIVATE terrastat_hal_storage
                      PkgConfig::TOMLPP)
