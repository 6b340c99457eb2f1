#include "pipeline/scan_buffers.hpp"

#include <cmath>

#include "core/common/point.hpp"
#include "hal/velodyne/model.hpp"
#include "hal/velodyne/packet_format.hpp"

namespace terrastat::pipeline {

ScanBufferNeed scan_buffer_need(const LidarStageConfig& lidar, TimeNs hold_ns) noexcept {
  ScanBufferNeed n;
  n.scans_per_s = lidar.spin_hz * static_cast<double>(lidar.sectors_per_revolution);
  n.hold_s = to_seconds(hold_ns);
  n.slots = static_cast<std::uint32_t>(std::ceil(n.scans_per_s * n.hold_s)) + 2U;
  const double returns_per_s =
      hal::velodyne::peak_packet_rate_hz(lidar.model, lidar.hdl64e_return_mode) *
      static_cast<double>(hal::velodyne::kMaxPointsPerPacket);
  n.points = static_cast<std::size_t>(std::ceil(returns_per_s / n.scans_per_s)) +
             hal::velodyne::kMaxPointsPerPacket;
  return n;
}

std::uint64_t scan_buffer_bytes(const LidarStageConfig& lidar) noexcept {
  return std::uint64_t{lidar.scan_slots} * std::uint64_t{lidar.scan_capacity_points} *
         sizeof(LidarPoint);
}

}  // namespace terrastat::pipeline
