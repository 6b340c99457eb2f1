#pragma once
// Byte layout of the Velodyne UDP packets (docs/velodyne.md, protocols.md §1-2). Readers
// are explicit little-endian so the decoder never depends on host byte order or alignment.
#include <cstddef>
#include <cstdint>
#include <span>

namespace terrastat::hal::velodyne {

inline constexpr std::size_t kDataPacketSize = 1206;
inline constexpr std::size_t kPositionPacketSize = 512;
inline constexpr std::size_t kBlocksPerPacket = 12;
inline constexpr std::size_t kChannelsPerBlock = 32;
inline constexpr std::size_t kBlockSize =
    100;  // flag 2 + azimuth 2 + 32 x (distance 2 + reflectivity 1)
inline constexpr std::size_t kMaxPointsPerPacket = kBlocksPerPacket * kChannelsPerBlock;
inline constexpr std::size_t kStampOffset = 1200;
inline constexpr std::size_t kReturnModeOffset = 1204;
inline constexpr std::size_t kProductIdOffset = 1205;
inline constexpr std::uint16_t kFlagUpper = 0xEEFF;    // wire FF EE: lasers 0-31
inline constexpr std::uint16_t kFlagLower = 0xDDFF;    // wire FF DD: HDL-64E lasers 32-63
inline constexpr std::uint16_t kAzimuthUnits = 36000;  // 0.01 degree per unit

inline constexpr std::uint16_t kDataPort = 2368;
inline constexpr std::uint16_t kPositionPort = 8308;

// Position packet fields (protocols.md §2).
inline constexpr std::size_t kPosStampOffset = 198;
inline constexpr std::size_t kPosPpsOffset = 202;
inline constexpr std::size_t kPosNmeaOffset = 206;
inline constexpr std::size_t kPosNmeaMax = 128;

enum class ReturnMode : std::uint8_t {
  kUnknown = 0,
  kStrongest = 0x37,
  kLast = 0x38,
  kDual = 0x39
};

constexpr std::uint16_t load_le16(const std::uint8_t* p) noexcept {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8U));
}
// A block's azimuth in 0.01 degree units. 36000 (360.00 degrees) is the same direction as 0
// and some firmware sends it on the rotation's track; VeloView and nebula keep those
// blocks, so it is folded to 0. Values above 36000 stay out of range (counted, dropped).
constexpr std::uint16_t block_azimuth(const std::uint8_t* block) noexcept {
  const std::uint16_t az = load_le16(block + 2);
  return az == kAzimuthUnits ? std::uint16_t{0} : az;
}
constexpr std::uint32_t load_le32(const std::uint8_t* p) noexcept {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8U) |
         (static_cast<std::uint32_t>(p[2]) << 16U) | (static_cast<std::uint32_t>(p[3]) << 24U);
}
constexpr void store_le16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFU);
  p[1] = static_cast<std::uint8_t>(v >> 8U);
}
constexpr void store_le32(std::uint8_t* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<std::uint8_t>((v >> (8U * static_cast<unsigned>(i))) & 0xFFU);
  }
}

// Microseconds since the top of the hour stamped by the sensor into a data packet.
inline std::uint32_t data_packet_toh_us(std::span<const std::uint8_t> packet) noexcept {
  return packet.size() == kDataPacketSize ? load_le32(packet.data() + kStampOffset) : 0U;
}

constexpr ReturnMode return_mode_from_byte(std::uint8_t b) noexcept {
  switch (b) {
    case 0x37:
      return ReturnMode::kStrongest;
    case 0x38:
      return ReturnMode::kLast;
    case 0x39:
      return ReturnMode::kDual;
    default:
      return ReturnMode::kUnknown;
  }
}

}  // namespace terrastat::hal::velodyne
