# Readers of other tools' point clouds and trajectories (KITTI, PCD, PLY, CSV, TUM) and
# their conversion into point/pose sequence batches for `terrastat ingest`
# (docs/point-clouds.md). Small readers of our own: see cloud.hpp for why not PCL.
add_library(terrastat_io STATIC read_bounded.cpp field_table.cpp cloud.cpp kitti_bin.cpp pcd.cpp
                                ply.cpp csv_cloud.cpp pose_file.cpp scan_feed.cpp)
terrastat_target(terrastat_io)
target_link_libraries(terrastat_io PUBLIC terrastat_sim terrastat_core Eigen3::Eigen)
