#include <catch2/catch.hpp>

#include "core/common/crc.hpp"

TEST_CASE("NovAtel CRC check value", "[ins]") {
  const char* s = "123456789";
  REQUIRE(terrastat::crc32_novatel(std::as_bytes(std::span(s, 9))) == 0x2DFD2D88U);
}
