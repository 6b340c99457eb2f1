#pragma once
// Little-endian field encoding for the file and wire formats. Every target of the project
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

}  // namespace terrastat::le
