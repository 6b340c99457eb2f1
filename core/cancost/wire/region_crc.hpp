#pragma once
// CRC of a whole region's cell codes, carried in the commit frame so that a receiver knows
// its rebuilt region equals the transmitter's (a lost or misapplied delta shows as a
// mismatch until the next full refresh). Codes are packed two per byte, cell 2m in the low
// nibble, cell 2m+1 in the high nibble (an odd last cell leaves the high nibble zero), then
// CRC-16/CCITT-FALSE. Freestanding.
#include <cstddef>
#include <cstdint>

#include "core/cancost/wire/e2e.hpp"

namespace terrastat::cancost {

// codes: one 4-bit code per byte (higher bits ignored), n cells.
constexpr std::uint16_t region_crc(const std::uint8_t* codes, std::size_t n) noexcept {
  std::uint16_t reg = 0xFFFFU;
  for (std::size_t k = 0; k < n; k += 2) {
    const auto lo = static_cast<std::uint8_t>(codes[k] & 0x0FU);
    const auto hi = static_cast<std::uint8_t>(k + 1 < n ? (codes[k + 1] & 0x0FU) << 4U : 0U);
    const auto byte = static_cast<std::uint8_t>(lo | hi);
    reg = crc16_ccitt_update(reg, &byte, 1);
  }
  return reg;
}

}  // namespace terrastat::cancost
