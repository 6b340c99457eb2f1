#include "core/common/crc.hpp"

#include <array>

namespace terrastat {
namespace {

constexpr std::array<std::uint32_t, 256> make_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256U; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) {
      c = (c & 1U) != 0U ? (c >> 1U) ^ 0xEDB88320U : c >> 1U;
    }
    table[i] = c;
  }
  return table;
}

constexpr std::array<std::uint32_t, 256> kTable = make_table();

}  // namespace

std::uint32_t crc32_update(std::uint32_t reg, std::span<const std::byte> data) noexcept {
  for (const std::byte b : data) {
    reg = kTable[(reg ^ static_cast<std::uint32_t>(b)) & 0xFFU] ^ (reg >> 8U);
  }
  return reg;
}

}  // namespace terrastat
