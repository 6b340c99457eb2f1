#pragma once
// Velodyne position/telemetry packet (UDP 8308, 512 B): top-of-hour stamp, PPS status and
// the NMEA sentence relayed from the GPS receiver. Parsing is allocation-free; the NMEA
// text is copied into a fixed buffer.
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include "core/common/time.hpp"

namespace terrastat::hal::velodyne {

enum class PpsStatus : std::uint8_t { kAbsent = 0, kSynchronizing = 1, kLocked = 2, kError = 3 };

struct PositionPacket {
  std::uint32_t toh_us = 0;
  PpsStatus pps = PpsStatus::kAbsent;
  std::array<char, 129> nmea{};  // NUL-terminated
  std::uint8_t nmea_length = 0;
  [[nodiscard]] std::string_view sentence() const { return {nmea.data(), nmea_length}; }
};

enum class PositionError : std::uint8_t { kNone, kWrongSize, kBadPps, kStampOutOfRange };

// nullopt with *error set when the packet is malformed; an empty NMEA field is valid (no GPS).
std::optional<PositionPacket> parse_position_packet(std::span<const std::uint8_t> packet,
                                                    PositionError* error) noexcept;

struct Gprmc {
  TimeNs utc_ns = 0;   // UTC since the Unix epoch
  bool valid = false;  // status 'A'
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double speed_mps = 0.0;
  double course_deg = 0.0;
};

enum class NmeaError : std::uint8_t { kNone, kNotRmc, kBadChecksum, kMalformed };

// $GPRMC / $GNRMC. The checksum is verified when present.
std::optional<Gprmc> parse_gprmc(std::string_view sentence, NmeaError* error) noexcept;

// Data-packet stamps (microseconds since the top of the UTC hour) resolve with
// terrastat::resolve_top_of_hour (core/common/top_of_hour.hpp).

}  // namespace terrastat::hal::velodyne
