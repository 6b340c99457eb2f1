#pragma once
// How many scan buffers, and how large, the lidar stage needs for the sensor it is
// configured for: the start-up check that a configuration's `[lidar] scan_slots` and
// `scan_capacity_points` hold what the sensor can send (config/firmware_config_check.cpp).
//
// Slots: a scan waits on the scan ring until the map job whose watermark passes it takes it,
// and while no pose covers it, until it is `map.pose_wait_s` behind that watermark (then it
// is dropped as without pose). The longest wait, `hold`, is pose_wait + the watermark's lag
// + one map period (the next release). Buffers needed: the scans of `hold`, rounded up, plus
// the one the assembler is filling and the one the map job holds. Fewer, and an INS outage
// longer than a few scans makes the assembler drop packets for want of a buffer (counted,
// but those packets' scans were still waiting for a pose that may yet come).
//
// Points: one scan is 1/sectors of a revolution; at the model's peak packet rate
// (hal/velodyne/model.hpp) that is rate × returns per packet / scans a second, plus one
// packet, since a scan starts inside the packet that crosses its sector boundary.
//
// Pure arithmetic, no allocation; not on any periodic path.
#include <cstddef>
#include <cstdint>

#include "core/common/time.hpp"
#include "pipeline/lidar_stage.hpp"

namespace terrastat::pipeline {

struct ScanBufferNeed {
  double scans_per_s = 0.0;  // spin_hz × sectors_per_revolution
  double hold_s = 0.0;       // the longest a scan can wait (as given)
  std::uint32_t slots = 0;   // ceil(scans_per_s × hold_s) + 2
  std::size_t points = 0;    // returns in one scan at the peak packet rate, plus a packet's
};

// `hold_ns` >= 0; `lidar` passed its own check_config (spin_hz in 5..20, sectors 1..36).
ScanBufferNeed scan_buffer_need(const LidarStageConfig& lidar, TimeNs hold_ns) noexcept;

// Bytes the lidar stage's scan buffers take (the assembler's pool, allocated at its init):
// scan_slots × scan_capacity_points returns of sizeof(LidarPoint). 16 MiB by default.
std::uint64_t scan_buffer_bytes(const LidarStageConfig& lidar) noexcept;

}  // namespace terrastat::pipeline
