#pragma once
// NovAtel INSPVACMP / INSPVASDCMP payloads (protocols.md section 4, the inverse of
// ins_can.hpp's decoders) for the simulator and tests: each field rounded to its encoding's
// step (latitude/longitude 180/2^39 deg, height 0.1 mm, velocity 2 mm/s, attitude 0.01 deg,
// time 1 ms, sigmas 1 mm or 0.01 deg), saturated at its range. Then split into NMEA 2000
// fast-packet frames with n2k::encode_fast_packet. No allocation.
#include <array>
#include <cstdint>
#include <span>

#include "hal/ins/ins_can.hpp"

namespace terrastat::hal::ins {

// Bytes written (kInsPvaCmpBytes / kInsPvaSdCmpBytes), 0 if `out` is too small.
std::size_t encode_inspvacmp(const InsPvaCmp& c, std::span<std::uint8_t> out) noexcept;
std::size_t encode_inspvasdcmp(const InsPvaSdCmp& s, std::span<std::uint8_t> out) noexcept;

}  // namespace terrastat::hal::ins
