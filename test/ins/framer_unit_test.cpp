#include <catch2/catch.hpp>

#include "core/common/crc.hpp"

TEST_CASE("NovAtel CRC check value", "[ins]") {
  const char* s = "123456789";
  REQUIRE(terrastat::crc32_novatel(std::as_bytes(std::span(s, 9))) == 0x2DFD2D88U);
}

#include <vector>

#include "hal/ins/novatel_framer.hpp"

TEST_CASE("framer back-pressure counts refused writes, not bytes, and loses nothing",
          "[ins][framer]") {
  namespace nv = terrastat::hal::novatel;
  // 40,000 bytes of text (no sync byte): taken and skipped as text, nothing framed.
  const std::vector<std::byte> junk(40000, std::byte{'x'});
  nv::Framer framer;
  nv::Frame frame;
  std::span<const std::byte> rest(junk);
  const std::size_t first = framer.write(rest);
  CHECK(first == nv::Framer::kCapacity);  // the empty buffer takes exactly its capacity
  CHECK(framer.stats().short_writes == 1);
  CHECK(framer.stats().bytes_in == nv::Framer::kCapacity);
  rest = rest.subspan(first);
  // Offering the same remainder again without draining is refused again: one more short
  // write, still no bytes counted twice. (Negative control for the old per-byte counter,
  // which would now read 2 x 7,232.)
  CHECK(framer.write(rest) == 0);
  CHECK(framer.stats().short_writes == 2);
  while (framer.next(frame)) {
  }
  CHECK(framer.write(rest) == rest.size());
  while (framer.next(frame)) {
  }
  framer.finish();
  CHECK(framer.stats().short_writes == 2);
  CHECK(framer.stats().bytes_in == junk.size());
  CHECK(framer.stats().text_bytes + framer.stats().truncated_bytes == junk.size());
}
