#pragma once
// Little-endian field encoding for the file and wire formats. Callers check the buffer
// length once; the accessors assume it is sufficient. Every target of the project
// (x86-64 hosts, the aarch64 ECU) is little-endian; the assert makes that a build error
// rather than a silent byte swap if it ever stops being true.
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

namespace terrastat::le {

static_assert(std::endian::native == std::endian::little, "formats assume a little-endian host");

template <class T>
inline void put(std::span<std::byte> out, std::size_t offset, T v) noexcept {
  std::memcpy(out.data() + offset, &v, sizeof v);
}

template <class T>
inline T get(std::span<const std::byte> in, std::size_t offset) noexcept {
  T v{};
  std::memcpy(&v, in.data() + offset, sizeof v);
  return v;
}

// Named forms for wire decoders, which read many fields of fixed types.
inline std::uint8_t u8(std::span<const std::byte> s, std::size_t o) noexcept {
  return get<std::uint8_t>(s, o);
}
inline std::uint16_t u16(std::span<const std::byte> s, std::size_t o) noexcept {
  return get<std::uint16_t>(s, o);
}
inline std::uint32_t u32(std::span<const std::byte> s, std::size_t o) noexcept {
  return get<std::uint32_t>(s, o);
}
inline float f32(std::span<const std::byte> s, std::size_t o) noexcept { return get<float>(s, o); }
inline double f64(std::span<const std::byte> s, std::size_t o) noexcept {
  return get<double>(s, o);
}
inline void put_u8(std::span<std::byte> s, std::size_t o, std::uint8_t v) noexcept { put(s, o, v); }
inline void put_u16(std::span<std::byte> s, std::size_t o, std::uint16_t v) noexcept {
  put(s, o, v);
}
inline void put_u32(std::span<std::byte> s, std::size_t o, std::uint32_t v) noexcept {
  put(s, o, v);
}
inline void put_f32(std::span<std::byte> s, std::size_t o, float v) noexcept { put(s, o, v); }
inline void put_f64(std::span<std::byte> s, std::size_t o, double v) noexcept { put(s, o, v); }

}  // namespace terrastat::le
