#pragma once
// End-to-end protection of the cost-cell frames (docs/can-protocol.md §E2E). Freestanding:
// <cstdint>/<cstddef> only, no allocation, no exceptions, so the vehicle controller's
// receiver (core/cancost/rx) compiles the same code on a microcontroller.
//
// Classic frames: AUTOSAR E2E Profile 01, data-id mode BOTH, CRC at byte 0 and the 4-bit
// alive counter (0..14) in the low nibble of byte 1. The CRC is CRC-8/SAE-J1850 (poly 0x1D)
// run over the data id's low byte, its high byte, then bytes 1..len-1; AUTOSAR's chained
// Crc_CalculateCRC8 calls (start 0xFF, xor 0xFF on every call) net out to register 0x00 and
// no final xor, which is what crc8_p01 computes.
// FD frames: Profile 05 style: CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) over bytes
// 2..len-1 then the data id's low and high byte, stored little-endian in bytes 0..1; the
// 8-bit counter is byte 2.
#include <cstddef>
#include <cstdint>

namespace terrastat::cancost {

// The J1850 CRC-8 register update, MSB first. Bitwise rather than a table: 8 bytes per
// frame, and a table would be 256 bytes of flash the microcontroller build may not spare.
constexpr std::uint8_t crc8_j1850_update(std::uint8_t reg, const std::uint8_t* data,
                                         std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    reg = static_cast<std::uint8_t>(reg ^ data[i]);
    for (int b = 0; b < 8; ++b) {
      const unsigned r = reg;
      reg = (r & 0x80U) != 0 ? static_cast<std::uint8_t>((r << 1U) ^ 0x1DU)
                             : static_cast<std::uint8_t>(r << 1U);
    }
  }
  return reg;
}

// CRC-8/SAE-J1850 as catalogued (init 0xFF, xorout 0xFF; check("123456789") = 0x4B).
constexpr std::uint8_t crc8_sae_j1850(const std::uint8_t* data, std::size_t n) noexcept {
  return static_cast<std::uint8_t>(crc8_j1850_update(0xFFU, data, n) ^ 0xFFU);
}

constexpr std::uint16_t crc16_ccitt_update(std::uint16_t reg, const std::uint8_t* data,
                                           std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    reg = static_cast<std::uint16_t>(reg ^ static_cast<std::uint16_t>(data[i] << 8U));
    for (int b = 0; b < 8; ++b) {
      const unsigned r = reg;
      reg = (r & 0x8000U) != 0 ? static_cast<std::uint16_t>((r << 1U) ^ 0x1021U)
                               : static_cast<std::uint16_t>(r << 1U);
    }
  }
  return reg;
}

// CRC-16/CCITT-FALSE (check("123456789") = 0x29B1).
constexpr std::uint16_t crc16_ccitt_false(const std::uint8_t* data, std::size_t n) noexcept {
  return crc16_ccitt_update(0xFFFFU, data, n);
}

inline constexpr std::uint8_t kP01CounterModulo = 15;  // 0..14; 15 is never valid

// Profile 01 CRC of an 8-byte (or shorter, len >= 2) classic payload.
constexpr std::uint8_t crc8_p01(const std::uint8_t* frame, std::size_t len,
                                std::uint16_t data_id) noexcept {
  const std::uint8_t id[2] = {static_cast<std::uint8_t>(data_id & 0xFFU),
                              static_cast<std::uint8_t>(data_id >> 8U)};
  std::uint8_t reg = crc8_j1850_update(0x00U, id, 2);
  return crc8_j1850_update(reg, frame + 1, len - 1);
}

// Writes the counter nibble (high nibble of byte 1 kept) and the CRC.
constexpr void p01_protect(std::uint8_t* frame, std::size_t len, std::uint16_t data_id,
                           std::uint8_t counter) noexcept {
  frame[1] = static_cast<std::uint8_t>((frame[1] & 0xF0U) | (counter & 0x0FU));
  frame[0] = crc8_p01(frame, len, data_id);
}

constexpr std::uint8_t p01_counter(const std::uint8_t* frame) noexcept {
  return static_cast<std::uint8_t>(frame[1] & 0x0FU);
}

// True when the CRC matches and the counter is in range.
constexpr bool p01_check(const std::uint8_t* frame, std::size_t len,
                         std::uint16_t data_id) noexcept {
  return len >= 2 && p01_counter(frame) < kP01CounterModulo &&
         frame[0] == crc8_p01(frame, len, data_id);
}

constexpr std::uint16_t crc16_p05(const std::uint8_t* frame, std::size_t len,
                                  std::uint16_t data_id) noexcept {
  const std::uint8_t id[2] = {static_cast<std::uint8_t>(data_id & 0xFFU),
                              static_cast<std::uint8_t>(data_id >> 8U)};
  const std::uint16_t reg = crc16_ccitt_update(0xFFFFU, frame + 2, len - 2);
  return crc16_ccitt_update(reg, id, 2);
}

constexpr void p05_protect(std::uint8_t* frame, std::size_t len, std::uint16_t data_id,
                           std::uint8_t counter) noexcept {
  frame[2] = counter;
  const std::uint16_t crc = crc16_p05(frame, len, data_id);
  frame[0] = static_cast<std::uint8_t>(crc & 0xFFU);
  frame[1] = static_cast<std::uint8_t>(crc >> 8U);
}

constexpr bool p05_check(const std::uint8_t* frame, std::size_t len,
                         std::uint16_t data_id) noexcept {
  if (len < 3) {
    return false;
  }
  const std::uint16_t crc = crc16_p05(frame, len, data_id);
  return frame[0] == static_cast<std::uint8_t>(crc & 0xFFU) &&
         frame[1] == static_cast<std::uint8_t>(crc >> 8U);
}

}  // namespace terrastat::cancost
