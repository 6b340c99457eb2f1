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

#include <cstdio>
#include <string>

namespace {

// "#" + text + "*" + the CRC-32 of text in eight hex digits: a valid ASCII log by the
// manual's definition (the CRC covers the characters between the sync and the '*').
std::string ascii_frame(const std::string& text) {
  const std::uint32_t crc = terrastat::crc32_novatel(std::as_bytes(std::span(text)));
  char hex[9];
  std::snprintf(hex, sizeof hex, "%08x", crc);
  return "#" + text + "*" + hex;
}

struct Fed {
  std::size_t frames = 0;
  std::string text;
  terrastat::hal::novatel::FramerStats stats;
};

Fed feed_in_chunks(const std::string& s, std::size_t chunk) {
  namespace nv = terrastat::hal::novatel;
  nv::Framer framer;
  nv::Frame frame;
  Fed out;
  std::span<const std::byte> rest = std::as_bytes(std::span(s));
  while (!rest.empty()) {
    rest = rest.subspan(framer.write(rest.first(std::min(chunk, rest.size()))));
    while (framer.next(frame)) {
      ++out.frames;
      out.text = std::string(frame.text);
    }
  }
  framer.finish();
  out.stats = framer.stats();
  return out;
}

}  // namespace

// The ASCII scan resumes where the previous read stopped (a serial port delivers a 1.5 KiB
// log a few bytes at a time): the same frame must come out whatever the chunking, and a
// bad character arriving in a later read must still reject it (the resumed scan checks
// every new byte; negative control).
TEST_CASE("framer: an ASCII frame in reads of any size is framed once and checked whole",
          "[ins][framer]") {
  std::string text = "BESTPOSA,COM1,0,55.0,FINESTEERING,2167,144140.000,02000040,cdba,32768;";
  while (text.size() < 1500) {
    text += "SOL_COMPUTED,NARROW_INT,51.15043699323,-114.03067780561,1097.3483,-17.0000,";
  }
  const std::string frame = ascii_frame(text);
  for (const std::size_t chunk :
       {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{97}, frame.size()}) {
    INFO("chunk " << chunk);
    const Fed f = feed_in_chunks("garbage\r\n" + frame + "\r\n", chunk);
    CHECK(f.frames == 1);
    CHECK(f.text == text);
    CHECK(f.stats.frames_ascii == 1);
    CHECK(f.stats.ascii_format_errors == 0);
  }
  std::string bad = frame;
  bad[1000] = '\x01';  // non-printable: not a frame, whenever it arrives
  for (const std::size_t chunk : {std::size_t{1}, std::size_t{3}, bad.size()}) {
    INFO("bad, chunk " << chunk);
    const Fed f = feed_in_chunks(bad, chunk);
    CHECK(f.frames == 0);
    CHECK(f.stats.ascii_format_errors >= 1);
  }
  // A '*' arriving late after the resume point: the CRC after it is checked as before
  // (one flipped hex digit: a CRC error, not a frame).
  std::string wrong_crc = frame;
  wrong_crc.back() = wrong_crc.back() == '0' ? '1' : '0';
  const Fed w = feed_in_chunks(wrong_crc, 1);
  CHECK(w.frames == 0);
  CHECK(w.stats.crc_errors == 1);
}
