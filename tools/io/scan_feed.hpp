#pragma once
// Point clouds with a trajectory as the batches of a point/pose sequence (tools/sim
// sequence_file.hpp), one scan at a time, so that `terrastat ingest` maps them through
// the same replay as a .tsq file (tools/sim/replay.hpp replay_batches) — no second map
// builder. Frames (docs/point-clouds.md):
//  * every pose file gives the pose of the lidar (the frame the cloud's points are in) in
//    a z-up map frame: TUM and CSV as they are; KITTI's camera-0 poses are turned into the
//    lidar's with the calibration, lidar_in_map = F · P_i · Tr, F taking KITTI's camera
//    frame (x right, y down, z forward) to terrastat's (x forward, y left, z up); without a
//    calibration Tr = F⁻¹ (the lidar at the camera, axes as KITTI's Velodyne);
//  * the lidar mount (lidar → vehicle, --mount) then gives the vehicle's pose,
//    vehicle = lidar_in_map · mount⁻¹, which the map takes with the mount, so a point
//    lands at lidar_in_map · p whatever the mount: the mount decides only where the
//    vehicle is (its height band, the rollover path);
//  * scan i takes pose i (counts must match); its time is the pose's (TUM, CSV) or
//    i · scan period (KITTI, a fixed pose); per-point times are added to it.
// Allocates; not for real-time paths.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/common/pose.hpp"
#include "tools/io/cloud.hpp"
#include "tools/io/pose_file.hpp"
#include "tools/sim/sequence_file.hpp"

namespace terrastat::io {

inline constexpr std::size_t kMaxScans = kMaxPoses;

struct FeedConfig {
  std::vector<std::string> scans;  // cloud files, in scan order
  CloudFormat format = CloudFormat::kKittiBin;
  PoseFormat pose_format = PoseFormat::kKitti;
  std::vector<StampedPose> poses;                // from read_poses; empty with fixed_pose
  std::optional<Pose> fixed_pose;                // one lidar pose for every scan (map frame)
  std::optional<Eigen::Isometry3d> velo_to_cam;  // KITTI calibration (Tr)
  Extrinsic mount;                               // lidar → vehicle
  PoseSigma sigma;                               // reported with every pose (pose files carry none)
  double scan_period_s = 0.1;                    // KITTI and fixed poses: the scans' spacing
};

struct FeedCounters {
  std::uint64_t scans = 0;
  std::uint64_t points = 0;
  std::uint64_t non_finite = 0;   // points dropped by the readers
  std::uint64_t timed_scans = 0;  // scans with per-point times
};

// KITTI camera pose and Velodyne → camera calibration → the lidar's pose in the map frame.
Eigen::Isometry3d kitti_lidar_in_map(const Eigen::Isometry3d& cam_pose,
                                     const std::optional<Eigen::Isometry3d>& velo_to_cam);
Eigen::Isometry3d isometry_of(const Extrinsic& e);
Eigen::Isometry3d isometry_of(const Pose& p);
// The vehicle's pose (Z-Y-X angles) from the lidar's and the mount; `t_ns`, `sigma` as given.
Pose vehicle_pose(const Eigen::Isometry3d& lidar_in_map, const Extrinsic& mount, TimeNs t_ns,
                  const PoseSigma& sigma);

class ScanFeed {
 public:
  // Checks the configuration (counts, times) and reads the first scan, so that
  // point_times() is known before the replay starts. Empty string on success.
  std::string open(FeedConfig config);
  // The next scan as a batch; false at the end or on an error (then error() is set).
  bool next(sim::Batch& out);
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] bool point_times() const { return first_.has_time; }
  [[nodiscard]] const FeedCounters& counters() const { return counters_; }
  [[nodiscard]] std::size_t size() const { return config_.scans.size(); }

 private:
  bool make_batch(std::size_t i, Cloud& cloud, sim::Batch& out);
  FeedConfig config_;
  Cloud first_;
  std::size_t next_ = 0;
  std::string error_;
  FeedCounters counters_;
};

}  // namespace terrastat::io
