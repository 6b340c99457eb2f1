#pragma once
// A scene for PacketEncoder made from points (simulator output, a decoded capture): the
// points are binned by laser and beam azimuth, and a firing returns the range of the point
// in its bin. Built once (allocates at construction); lookups allocate nothing.
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <vector>

#include "core/common/point.hpp"
#include "hal/velodyne/encoder.hpp"

namespace terrastat::hal::velodyne {

class PointScene {
 public:
  // bin_deg: azimuth bin width; a firing whose bin holds no point gets no return.
  PointScene(std::span<const LidarPoint> points, std::size_t lasers, double bin_deg = 0.2)
      : bins_(static_cast<std::size_t>(std::ceil(360.0 / bin_deg))),
        lasers_(lasers),
        table_(bins_ * lasers, SceneReturn{}) {
    for (const LidarPoint& p : points) {
      if (p.laser >= lasers_) {
        continue;
      }
      const double r = std::sqrt(static_cast<double>(p.x) * p.x + static_cast<double>(p.y) * p.y +
                                 static_cast<double>(p.z) * p.z);
      // Velodyne azimuth (clockwise from forward) of the point's direction.
      const double az = std::atan2(-static_cast<double>(p.y), static_cast<double>(p.x));
      table_[index(p.laser, az)] = {r, static_cast<std::uint8_t>(std::lround(p.intensity))};
    }
  }

  SceneReturn operator()(std::uint8_t laser, double azimuth_rad,
                         double /*elevation*/) const noexcept {
    return laser < lasers_ ? table_[index(laser, azimuth_rad)] : SceneReturn{};
  }

 private:
  [[nodiscard]] std::size_t index(std::size_t laser, double az) const noexcept {
    constexpr double kTwoPi = 2.0 * std::numbers::pi;
    double a = std::fmod(az, kTwoPi);
    a += a < 0.0 ? kTwoPi : 0.0;
    auto bin = static_cast<std::size_t>(a / kTwoPi * static_cast<double>(bins_));
    bin = bin >= bins_ ? 0 : bin;
    return laser * bins_ + bin;
  }

  std::size_t bins_;
  std::size_t lasers_;
  std::vector<SceneReturn> table_;
};

}  // namespace terrastat::hal::velodyne
