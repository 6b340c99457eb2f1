#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include "core/common/crc.hpp"

namespace {
std::vector<std::byte> bytes(const char* s) {
  std::vector<std::byte> out(std::strlen(s));
  std::memcpy(out.data(), s, out.size());
  return out;
}
}  // namespace

TEST_CASE("crc32 check values of both parameterisations", "[crc]") {
  const auto check = bytes("123456789");
  // Catalogue check values: CRC-32/ISO-HDLC and NovAtel's (init 0, no xorout).
  CHECK(terrastat::crc32_iso(check) == 0xCBF43926U);
  CHECK(terrastat::crc32_novatel(check) == 0x2DFD2D88U);
}

TEST_CASE("crc32 can be computed in chunks", "[crc]") {
  const auto data = bytes("terrastat: the quick brown fox jumps over the lazy dog");
  const std::span<const std::byte> all(data);
  std::uint32_t reg = 0xFFFFFFFFU;
  reg = terrastat::crc32_update(reg, all.first(7));
  reg = terrastat::crc32_update(reg, all.subspan(7));
  CHECK((reg ^ 0xFFFFFFFFU) == terrastat::crc32_iso(all));
}
