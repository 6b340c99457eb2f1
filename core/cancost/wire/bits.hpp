#pragma once
// Intel (little-endian) signal packing as a DBC's `@1` signals define it: bit k of the
// payload is bit (k mod 8) of byte k/8; a signal of length n starting at bit s occupies
// payload bits s..s+n-1, least significant first. Freestanding, no allocation.
#include <cstddef>
#include <cstdint>

namespace terrastat::cancost {

// Precondition: start + len <= 8 * payload size, 1 <= len <= 32.
constexpr void put_bits(std::uint8_t* payload, unsigned start, unsigned len,
                        std::uint32_t value) noexcept {
  for (unsigned i = 0; i < len; ++i) {
    const unsigned pos = start + i;
    const auto mask = static_cast<std::uint8_t>(1U << (pos % 8U));
    if (((value >> i) & 1U) != 0) {
      payload[pos / 8U] = static_cast<std::uint8_t>(payload[pos / 8U] | mask);
    } else {
      payload[pos / 8U] = static_cast<std::uint8_t>(payload[pos / 8U] & ~mask);
    }
  }
}

constexpr std::uint32_t get_bits(const std::uint8_t* payload, unsigned start,
                                 unsigned len) noexcept {
  std::uint32_t v = 0;
  for (unsigned i = 0; i < len; ++i) {
    const unsigned pos = start + i;
    v |= static_cast<std::uint32_t>((payload[pos / 8U] >> (pos % 8U)) & 1U) << i;
  }
  return v;
}

// Two's-complement sign extension of a len-bit field.
constexpr std::int32_t sign_extend(std::uint32_t raw, unsigned len) noexcept {
  const std::uint32_t sign = 1U << (len - 1U);
  return static_cast<std::int32_t>((raw ^ sign) - sign);
}

}  // namespace terrastat::cancost
