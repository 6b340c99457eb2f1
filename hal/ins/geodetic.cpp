#include "hal/ins/geodetic.hpp"

#include <cmath>

namespace terrastat::hal::ins {

Vec3 geodetic_to_ecef(const Geodetic& g) noexcept {
  const double e2 = kWgs84F * (2.0 - kWgs84F);
  const double s = std::sin(g.latitude_rad);
  const double c = std::cos(g.latitude_rad);
  const double n = kWgs84A / std::sqrt(1.0 - e2 * s * s);  // prime vertical radius
  return {(n + g.height_m) * c * std::cos(g.longitude_rad),
          (n + g.height_m) * c * std::sin(g.longitude_rad), (n * (1.0 - e2) + g.height_m) * s};
}

LocalEnu::LocalEnu(const Geodetic& origin) noexcept
    : origin_(origin),
      origin_ecef_(geodetic_to_ecef(origin)),
      sin_lat_(std::sin(origin.latitude_rad)),
      cos_lat_(std::cos(origin.latitude_rad)),
      sin_lon_(std::sin(origin.longitude_rad)),
      cos_lon_(std::cos(origin.longitude_rad)) {}

Vec3 LocalEnu::to_enu(const Geodetic& g) const noexcept {
  const Vec3 p = geodetic_to_ecef(g);
  const double dx = p.x - origin_ecef_.x;
  const double dy = p.y - origin_ecef_.y;
  const double dz = p.z - origin_ecef_.z;
  return {-sin_lon_ * dx + cos_lon_ * dy,
          -sin_lat_ * cos_lon_ * dx - sin_lat_ * sin_lon_ * dy + cos_lat_ * dz,
          cos_lat_ * cos_lon_ * dx + cos_lat_ * sin_lon_ * dy + sin_lat_ * dz};
}

}  // namespace terrastat::hal::ins
