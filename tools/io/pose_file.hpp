#pragma once
// Trajectories and calibrations from other tools' text files, for `terrastat ingest`
// (docs/point-clouds.md states the frames):
//   KITTI poses.txt: one line per scan, the 12 row-major values of a 3x4 matrix
//     [R | t], the pose of camera 0 in the frame of camera 0 at the first scan (x right,
//     y down, z forward), metres; no time;
//   TUM: "t x y z qx qy qz qw" per line (seconds; metres; a unit quaternion, Hamilton,
//     scalar last), '#' comments;
//   CSV: a header naming t,x,y,z and then either qx,qy,qz,qw or roll,pitch,yaw (radians,
//     terrastat's Z-Y-X convention), one pose per line;
//   KITTI calibration (calib.txt of the odometry set: "Tr: 12 values"; or
//     calib_velo_to_cam.txt of the raw set: "R: 9 values" and "T: 3 values"): the
//     Velodyne-to-camera-0 transform.
// Every value must be finite, rotations must be rotations (orthonormal within 1e-3,
// determinant +1; quaternions of norm 1 within 1e-3, then normalised), TUM and CSV times
// strictly increasing. Errors name the file and the line. Allocates; not real-time.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/common/time.hpp"

namespace terrastat::io {

inline constexpr std::size_t kMaxPoses = 1'000'000;

enum class PoseFormat : std::uint8_t { kKitti, kTum, kCsv };

struct StampedPose {
  bool has_time = false;  // TUM and CSV
  double t_s = 0.0;       // seconds, the file's own clock
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
};

// Empty string on success, else "PATH: line N: reason".
std::string read_poses(const std::string& path, PoseFormat format, std::vector<StampedPose>& out);

// Velodyne → camera 0 (KITTI calibration file). Empty string on success.
std::string read_kitti_calibration(const std::string& path, Eigen::Isometry3d& velo_to_cam);

// A rigid transform from 12 row-major [R | t] values; empty string or why it is not one.
std::string rigid_from_3x4(const double (&v)[12], Eigen::Isometry3d& out);

}  // namespace terrastat::io
