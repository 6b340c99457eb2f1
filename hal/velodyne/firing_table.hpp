#pragma once
// When and where each of the 12 x 32 channels of a data packet fired, per model and
// return mode: the time offset from the packet stamp, the laser it belongs to, which
// return it carries, and the offset from the start of its firing group that drives the
// azimuth interpolation. Built once at initialisation.
#include <array>
#include <cstdint>

#include "core/common/point.hpp"
#include "hal/velodyne/model.hpp"
#include "hal/velodyne/packet_format.hpp"

namespace terrastat::hal::velodyne {

struct Slot {
  std::int32_t time_offset_ns = 0;  // from the packet's ToH stamp
  std::uint8_t laser = 0;           // 0..63
  std::uint8_t pattern = 0;         // index into the per-packet angle table (<= 64)
  ReturnKind kind = ReturnKind::kStrongest;
  bool second_of_pair = false;  // dual return: the block that repeats its partner's azimuth
};

struct FiringTable {
  std::array<std::array<Slot, kChannelsPerBlock>, kBlocksPerPacket> slots{};
  std::array<std::int32_t, kBlocksPerPacket> group_start_ns{};  // time of the block's azimuth
  std::array<std::int32_t, 64> pattern_dt_ns{};                 // firing time after the group start
  std::array<std::uint8_t, 64> pattern_laser{};
  std::array<std::uint16_t, kBlocksPerPacket> expected_flag{};
  std::uint8_t pattern_count = 0;
  std::uint8_t blocks_per_group = 1;
  bool dual = false;
};

// HDL-64E timing follows VeloView (stamp = last firing of the packet, offsets negative);
// see docs/velodyne.md for why and for the alternatives.
FiringTable make_firing_table(Model model, ReturnMode mode) noexcept;

}  // namespace terrastat::hal::velodyne
