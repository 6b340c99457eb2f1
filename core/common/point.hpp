#pragma once
// One lidar return as the HAL hands it to the map: Cartesian in the sensor frame
// (x forward, y left, z up: REP-103), with its own acquisition time so that the map can
// transform it with the pose at that time.
#include <cstdint>
#include <type_traits>

#include "core/common/time.hpp"

namespace terrastat {

enum class ReturnKind : std::uint8_t { kStrongest = 0, kLast = 1, kSecondStrongest = 2 };

struct LidarPoint {
  float x = 0.0F;  // metres, sensor frame
  float y = 0.0F;
  float z = 0.0F;
  float intensity = 0.0F;  // calibrated reflectivity as the sensor reports it (0..255)
  TimeNs t_ns = 0;         // acquisition time, GPS-referenced nanoseconds
  std::uint8_t laser = 0;  // channel index in the firing block
  std::uint8_t ring = 0;   // rank of the laser's elevation, 0 = lowest
  ReturnKind kind = ReturnKind::kStrongest;
  std::uint8_t reserved = 0;
  // Measured azimuth after interpolation, in the sensor's own convention: clockwise from
  // forward (x) seen from above, i.e. atan2(-y, x) of an ideal return, not REP-103's yaw.
  float azimuth_rad = 0.0F;
};
static_assert(std::is_trivially_copyable_v<LidarPoint>);
static_assert(sizeof(LidarPoint) == 32, "points are streamed in bulk; keep them one half line");

}  // namespace terrastat
