#include "hal/ins/attitude.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace terrastat::hal::ins {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}

double wrap_pi(double angle) noexcept {
  double a = std::remainder(angle, 2.0 * std::numbers::pi);
  if (a <= -std::numbers::pi) {
    a += 2.0 * std::numbers::pi;
  }
  return a;
}

Attitude attitude_from_novatel(double roll_deg, double pitch_deg, double azimuth_deg) noexcept {
  return {roll_deg * kDeg, -pitch_deg * kDeg, wrap_pi((90.0 - azimuth_deg) * kDeg)};
}

Quaternion quaternion_from_rpy(double roll, double pitch, double yaw) noexcept {
  const double cr = std::cos(roll / 2);
  const double sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2);
  const double sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2);
  const double sy = std::sin(yaw / 2);
  return {cy * cp * cr + sy * sp * sr, cy * cp * sr - sy * sp * cr, cy * sp * cr + sy * cp * sr,
          sy * cp * cr - cy * sp * sr};
}

Attitude rpy_from_quaternion(const Quaternion& q) noexcept {
  const double sinp = std::clamp(2.0 * (q.w * q.y - q.z * q.x), -1.0, 1.0);
  return {std::atan2(2.0 * (q.w * q.x + q.y * q.z), 1.0 - 2.0 * (q.x * q.x + q.y * q.y)),
          std::asin(sinp),
          std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))};
}

Quaternion slerp(const Quaternion& a, const Quaternion& b_in, double u) noexcept {
  Quaternion b = b_in;
  double d = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  if (d < 0.0) {  // q and -q are the same rotation; take the short way
    b = {-b.w, -b.x, -b.y, -b.z};
    d = -d;
  }
  double ka = 1.0 - u;
  double kb = u;
  if (d < 0.9995) {
    const double theta = std::acos(d);
    const double s = std::sin(theta);
    ka = std::sin((1.0 - u) * theta) / s;
    kb = std::sin(u * theta) / s;
  }
  Quaternion q{ka * a.w + kb * b.w, ka * a.x + kb * b.x, ka * a.y + kb * b.y, ka * a.z + kb * b.z};
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}

void rotation_matrix(const Attitude& a, double (&r)[3][3]) noexcept {
  const double cr = std::cos(a.roll);
  const double sr = std::sin(a.roll);
  const double cp = std::cos(a.pitch);
  const double sp = std::sin(a.pitch);
  const double cy = std::cos(a.yaw);
  const double sy = std::sin(a.yaw);
  r[0][0] = cy * cp;
  r[0][1] = cy * sp * sr - sy * cr;
  r[0][2] = cy * sp * cr + sy * sr;
  r[1][0] = sy * cp;
  r[1][1] = sy * sp * sr + cy * cr;
  r[1][2] = sy * sp * cr - cy * sr;
  r[2][0] = -sp;
  r[2][1] = cp * sr;
  r[2][2] = cp * cr;
}

}  // namespace terrastat::hal::ins
