#pragma once
// Time a frame occupies the bus, from the bits on the wire. The scheduler's budget uses the
// worst case (every stuffable run stuffed), so no payload can push a cycle past it:
//   classic: 8n + g + 13 + floor((g + 8n - 1) / 4), g = 34 (11-bit) or 54 (29-bit)
//   (SOF..CRC are stuffable; CRC delimiter, ACK, EOF and the 3-bit intermission are not).
// CAN FD (ISO 11898-1:2015): the arbitration phase (SOF..BRS: 17 or 36 bits plus at most
// floor((a-1)/4) stuff bits) and the tail (CRC delimiter, ACK, ACK delimiter, EOF, IFS:
// 13 bits) at the nominal rate; ESI, DLC and data with at most ceil((5 + 8n) / 4) dynamic
// stuff bits (the run may have begun before BRS), the 4-bit stuff count and the CRC (17
// bits up to 16 bytes, else 21) with one fixed stuff bit per 4 bits (6 or 7) at the data
// rate. Pure functions, no allocation.
#include <cstdint>

#include "core/cancost/wire_frame.hpp"

namespace terrastat::cancost {

struct BusRates {
  std::uint32_t nominal_bps = 500'000;
  std::uint32_t data_bps = 2'000'000;  // FD data phase (ignored for classic frames)
};

struct WireBits {
  std::uint32_t nominal = 0;  // bits at the nominal (arbitration) rate
  std::uint32_t data = 0;     // bits at the FD data rate
};

// Worst-case bits of a classic data frame with len (0..8) bytes.
std::uint32_t classic_worst_bits(std::uint8_t len, bool extended) noexcept;
// Worst-case bits of an FD frame with bit-rate switch, len a valid FD length.
WireBits fd_worst_bits(std::uint8_t len, bool extended) noexcept;
WireBits worst_bits(const WireFrame& f) noexcept;

// The exact bits of this classic frame on the wire: its own CRC-15 computed and every
// stuff bit it needs counted. At most classic_worst_bits(f.len, f.extended).
std::uint32_t classic_exact_bits(const WireFrame& f) noexcept;

// Nanoseconds the bits take at these rates, rounded up.
std::int64_t bus_time_ns(WireBits bits, const BusRates& rates) noexcept;
inline std::int64_t worst_time_ns(const WireFrame& f, const BusRates& rates) noexcept {
  return bus_time_ns(worst_bits(f), rates);
}

}  // namespace terrastat::cancost
