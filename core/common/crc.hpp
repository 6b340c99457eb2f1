#pragma once
// Table-driven reflected CRC-32 (polynomial 0xEDB88320). Two users differ only in
// initial value and final xor: the map file format uses the common CRC-32 (init and
// xorout 0xFFFFFFFF, check "123456789" = 0xCBF43926); NovAtel's binary logs use init 0
// and no final xor (check 0x2DFD2D88, see NovAtel's "32-bit CRC" description).
#include <cstddef>
#include <cstdint>
#include <span>

namespace terrastat {

// Continue a reflected CRC-32 register over `data`. `reg` is the raw register (no final
// xor applied), so the calculation can be split across chunks.
std::uint32_t crc32_update(std::uint32_t reg, std::span<const std::byte> data) noexcept;

// CRC-32/ISO-HDLC as zlib computes it.
inline std::uint32_t crc32_iso(std::span<const std::byte> data) noexcept {
  return crc32_update(0xFFFFFFFFU, data) ^ 0xFFFFFFFFU;
}

// NovAtel's CRC-32: same table, init 0, no final xor.
inline std::uint32_t crc32_novatel(std::span<const std::byte> data) noexcept {
  return crc32_update(0U, data);
}

}  // namespace terrastat
