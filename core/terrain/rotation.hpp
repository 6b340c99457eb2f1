#pragma once
// Rotation matrices of the project's attitude convention (core/common/pose.hpp):
// R = Rz(yaw) * Ry(pitch) * Rx(roll), row-major.
#include <array>
#include <cmath>

namespace terrastat {

using Mat3 = std::array<double, 9>;

// p_out = r * p_in + t
struct RigidTransform {
  Mat3 r{};
  std::array<double, 3> t{};
};

inline Mat3 rotation_zyx(double roll, double pitch, double yaw) noexcept {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  return Mat3{cy * cp,
              cy * sp * sr - sy * cr,
              cy * sp * cr + sy * sr,
              sy * cp,
              sy * sp * sr + cy * cr,
              sy * sp * cr - cy * sr,
              -sp,
              cp * sr,
              cp * cr};
}

inline Mat3 mat_mul(const Mat3& a, const Mat3& b) noexcept {
  Mat3 c{};
  for (std::size_t i = 0; i < 3; ++i) {
    for (std::size_t j = 0; j < 3; ++j) {
      c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    }
  }
  return c;
}

}  // namespace terrastat
