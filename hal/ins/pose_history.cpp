#include "hal/ins/pose_history.hpp"

#include <algorithm>
#include <cmath>

#include "hal/ins/attitude.hpp"

namespace terrastat::hal::ins {

bool pose_is_finite(const Pose& p) noexcept {
  const double v[] = {p.x,        p.y,          p.z,           p.roll,
                      p.pitch,    p.yaw,        p.sigma.east,  p.sigma.north,
                      p.sigma.up, p.sigma.roll, p.sigma.pitch, p.sigma.yaw};
  return std::all_of(std::begin(v), std::end(v), [](double d) { return std::isfinite(d); });
}

Pose interpolate(const Pose& a, const Pose& b, TimeNs t_ns) noexcept {
  return interpolate(a, quaternion_from_rpy(a.roll, a.pitch, a.yaw), b,
                     quaternion_from_rpy(b.roll, b.pitch, b.yaw), t_ns);
}

Pose interpolate(const Pose& a, const Quaternion& qa, const Pose& b, const Quaternion& qb,
                 TimeNs t_ns) noexcept {
  const TimeNs span = b.t_ns - a.t_ns;
  const double u = span > 0 ? static_cast<double>(t_ns - a.t_ns) / static_cast<double>(span) : 0.0;
  Pose p;
  p.t_ns = t_ns;
  p.x = a.x + u * (b.x - a.x);
  p.y = a.y + u * (b.y - a.y);
  p.z = a.z + u * (b.z - a.z);
  const Quaternion q = slerp(qa, qb, u);
  const Attitude att = rpy_from_quaternion(q);
  p.roll = att.roll;
  p.pitch = att.pitch;
  p.yaw = att.yaw;
  p.sigma.east = std::max(a.sigma.east, b.sigma.east);
  p.sigma.north = std::max(a.sigma.north, b.sigma.north);
  p.sigma.up = std::max(a.sigma.up, b.sigma.up);
  p.sigma.roll = std::max(a.sigma.roll, b.sigma.roll);
  p.sigma.pitch = std::max(a.sigma.pitch, b.sigma.pitch);
  p.sigma.yaw = std::max(a.sigma.yaw, b.sigma.yaw);
  return p;
}

PoseHistory::PoseHistory(const PoseHistoryConfig& config)
    : config_(config), ring_(std::max<std::size_t>(config.capacity, 2)) {}

PushResult PoseHistory::push(const Pose& pose) noexcept {
  if (!pose_is_finite(pose)) {
    ++stats_.rejected_invalid;
    return PushResult::kInvalid;
  }
  if (size_ > 0 && pose.t_ns <= newest().t_ns) {
    ++stats_.rejected_not_increasing;
    return PushResult::kNotIncreasing;
  }
  if (size_ == ring_.size()) {
    head_ = (head_ + 1) % ring_.size();
    --size_;
    ++stats_.overwritten;
  }
  ring_[(head_ + size_) % ring_.size()] = {pose,
                                           quaternion_from_rpy(pose.roll, pose.pitch, pose.yaw)};
  ++size_;
  ++stats_.pushed;
  return PushResult::kOk;
}

std::size_t PoseHistory::floor_index(TimeNs t_ns) const noexcept {
  std::size_t lo = 0;  // get(lo).t_ns <= t_ns holds throughout
  std::size_t hi = size_;
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (get(mid).pose.t_ns <= t_ns) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return lo;
}

PoseLookup PoseHistory::at(TimeNs t_ns) const noexcept {
  PoseLookup r;
  if (size_ == 0) {
    return r;
  }
  if (t_ns < oldest().t_ns) {
    r.status = LookupStatus::kBeforeHistory;
    return r;
  }
  if (t_ns > newest().t_ns) {
    r.status = LookupStatus::kAfterHistory;
    return r;
  }
  const std::size_t i = floor_index(t_ns);
  const Entry& a = get(i);
  if (a.pose.t_ns == t_ns) {
    r.status = LookupStatus::kOk;
    r.pose = a.pose;
    return r;
  }
  const Entry& b = get(i + 1);
  if (b.pose.t_ns - a.pose.t_ns > config_.max_gap_ns) {
    r.status = LookupStatus::kGap;
    return r;
  }
  r.status = LookupStatus::kOk;
  r.pose = interpolate(a.pose, a.q, b.pose, b.q, t_ns);
  return r;
}

}  // namespace terrastat::hal::ins
