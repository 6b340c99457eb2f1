#include "tools/io/scan_feed.hpp"

#include <algorithm>
#include <cmath>

namespace terrastat::io {
namespace {

// KITTI camera axes (x right, y down, z forward) → terrastat's (x forward, y left, z up).
Eigen::Matrix3d camera_to_flu() {
  Eigen::Matrix3d f;
  f << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return f;
}

Eigen::Matrix3d zyx(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

Eigen::Isometry3d kitti_lidar_in_map(const Eigen::Isometry3d& cam_pose,
                                     const std::optional<Eigen::Isometry3d>& velo_to_cam) {
  Eigen::Isometry3d f = Eigen::Isometry3d::Identity();
  f.linear() = camera_to_flu();
  const Eigen::Isometry3d tr = velo_to_cam ? *velo_to_cam : f.inverse();
  return f * cam_pose * tr;
}

Eigen::Isometry3d isometry_of(const Extrinsic& e) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = zyx(e.roll, e.pitch, e.yaw);
  t.translation() = Eigen::Vector3d(e.x, e.y, e.z);
  return t;
}

Eigen::Isometry3d isometry_of(const Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = zyx(p.roll, p.pitch, p.yaw);
  t.translation() = Eigen::Vector3d(p.x, p.y, p.z);
  return t;
}

Pose vehicle_pose(const Eigen::Isometry3d& lidar_in_map, const Extrinsic& mount, TimeNs t_ns,
                  const PoseSigma& sigma) {
  const Eigen::Isometry3d v = lidar_in_map * isometry_of(mount).inverse();
  const Eigen::Matrix3d& r = v.linear();
  Pose p;
  p.t_ns = t_ns;
  p.x = v.translation().x();
  p.y = v.translation().y();
  p.z = v.translation().z();
  // R = Rz(yaw) Ry(pitch) Rx(roll): r(2,0) = -sin(pitch), r(1,0)/r(0,0) = tan(yaw),
  // r(2,1)/r(2,2) = tan(roll). At pitch = ±90° roll and yaw are not separable; a ground
  // vehicle's lidar is never there, and the clamp keeps asin in its domain.
  p.pitch = std::asin(std::clamp(-r(2, 0), -1.0, 1.0));
  p.yaw = std::atan2(r(1, 0), r(0, 0));
  p.roll = std::atan2(r(2, 1), r(2, 2));
  p.sigma = sigma;
  return p;
}

std::string ScanFeed::open(FeedConfig config) {
  config_ = std::move(config);
  const std::size_t n = config_.scans.size();
  if (n == 0) {
    return "no scans";
  }
  if (n > kMaxScans) {
    return "more than " + std::to_string(kMaxScans) + " scans";
  }
  if (!config_.fixed_pose && config_.poses.size() != n) {
    return std::to_string(n) + " scans but " + std::to_string(config_.poses.size()) +
           " poses: each scan needs its pose, in order";
  }
  if (!(config_.scan_period_s > 0.0 && config_.scan_period_s <= 10.0)) {
    return "scan period out of range";
  }
  for (const StampedPose& p : config_.poses) {
    if (p.has_time && !(std::abs(p.t_s) < 1e9)) {
      return "pose time beyond 1e9 s";
    }
  }
  if (auto err = read_cloud(config_.scans[0], config_.format, first_); !err.empty()) {
    return err;
  }
  return {};
}

bool ScanFeed::make_batch(std::size_t i, Cloud& cloud, sim::Batch& out) {
  Eigen::Isometry3d lidar;
  TimeNs t_ns =
      static_cast<TimeNs>(std::llround(static_cast<double>(i) * config_.scan_period_s * 1e9));
  if (config_.fixed_pose) {
    lidar = isometry_of(*config_.fixed_pose);
  } else {
    const StampedPose& sp = config_.poses[i];
    lidar = config_.pose_format == PoseFormat::kKitti
                ? kitti_lidar_in_map(sp.T, config_.velo_to_cam)
                : sp.T;
    if (sp.has_time) {
      t_ns = static_cast<TimeNs>(std::llround(sp.t_s * 1e9));
    }
  }
  out.reported = vehicle_pose(lidar, config_.mount, t_ns, config_.sigma);
  out.truth = out.reported;  // no ground truth beside the trajectory given
  if (cloud.has_time) {
    // The map places a chunk with the pose at its middle time: chunks must be time-ordered.
    std::stable_sort(cloud.points.begin(), cloud.points.end(),
                     [](const LidarPoint& a, const LidarPoint& b) { return a.t_ns < b.t_ns; });
    ++counters_.timed_scans;
  }
  for (LidarPoint& p : cloud.points) {
    p.t_ns += t_ns;
  }
  counters_.points += cloud.points.size();
  counters_.non_finite += cloud.non_finite;
  ++counters_.scans;
  out.points = std::move(cloud.points);
  return true;
}

bool ScanFeed::next(sim::Batch& out) {
  if (!error_.empty() || next_ == config_.scans.size()) {
    return false;
  }
  const std::size_t i = next_++;
  if (i == 0) {
    return make_batch(0, first_, out);
  }
  Cloud c;
  if (auto err = read_cloud(config_.scans[i], config_.format, c); !err.empty()) {
    error_ = err;
    return false;
  }
  return make_batch(i, c, out);
}

}  // namespace terrastat::io
