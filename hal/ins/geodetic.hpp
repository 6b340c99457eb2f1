#pragma once
// WGS-84 geodetic coordinates to a local East-North-Up map frame whose origin is fixed when
// the frame is created (docs/frames.md). Exact ECEF route, no small-area approximation, so
// the result is correct at any distance; the ENU axes are those of the origin.
namespace terrastat::hal::ins {

struct Geodetic {
  double latitude_rad = 0.0;
  double longitude_rad = 0.0;
  double height_m = 0.0;  // above the WGS-84 ellipsoid
};

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

inline constexpr double kWgs84A = 6378137.0;
inline constexpr double kWgs84F = 1.0 / 298.257223563;

Vec3 geodetic_to_ecef(const Geodetic& g) noexcept;

class LocalEnu {
 public:
  explicit LocalEnu(const Geodetic& origin) noexcept;

  // East, north, up of `g` relative to the origin (metres).
  [[nodiscard]] Vec3 to_enu(const Geodetic& g) const noexcept;
  [[nodiscard]] const Geodetic& origin() const noexcept { return origin_; }

 private:
  Geodetic origin_;
  Vec3 origin_ecef_;
  double sin_lat_, cos_lat_, sin_lon_, cos_lon_;
};

}  // namespace terrastat::hal::ins
