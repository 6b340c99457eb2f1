#pragma once
// Little-endian field access for wire formats, independent of the host's byte order and
// alignment. Callers check the buffer length once; the accessors assume it is sufficient.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <span>

namespace terrastat::hal::wire {

inline std::uint64_t load_le(std::span<const std::byte> s, std::size_t offset, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v |= static_cast<std::uint64_t>(s[offset + i]) << (8U * i);
  }
  return v;
}

inline std::uint8_t u8(std::span<const std::byte> s, std::size_t o) {
  return static_cast<std::uint8_t>(s[o]);
}
inline std::uint16_t u16(std::span<const std::byte> s, std::size_t o) {
  return static_cast<std::uint16_t>(load_le(s, o, 2));
}
inline std::uint32_t u32(std::span<const std::byte> s, std::size_t o) {
  return static_cast<std::uint32_t>(load_le(s, o, 4));
}
inline float f32(std::span<const std::byte> s, std::size_t o) {
  return std::bit_cast<float>(u32(s, o));
}
inline double f64(std::span<const std::byte> s, std::size_t o) {
  return std::bit_cast<double>(load_le(s, o, 8));
}

inline void store_le(std::span<std::byte> s, std::size_t offset, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    s[offset + i] = static_cast<std::byte>((v >> (8U * i)) & 0xFFU);
  }
}
inline void put_u8(std::span<std::byte> s, std::size_t o, std::uint8_t v) { s[o] = std::byte{v}; }
inline void put_u16(std::span<std::byte> s, std::size_t o, std::uint16_t v) {
  store_le(s, o, v, 2);
}
inline void put_u32(std::span<std::byte> s, std::size_t o, std::uint32_t v) {
  store_le(s, o, v, 4);
}
inline void put_f32(std::span<std::byte> s, std::size_t o, float v) {
  store_le(s, o, std::bit_cast<std::uint32_t>(v), 4);
}
inline void put_f64(std::span<std::byte> s, std::size_t o, double v) {
  store_le(s, o, std::bit_cast<std::uint64_t>(v), 8);
}

}  // namespace terrastat::hal::wire
