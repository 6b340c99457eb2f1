// Encoder round trips through the framer and decoder, and the framer's recovery from bad
// input: every defect counted, the next good frame kept, nothing allocated.
#include <catch2/catch.hpp>

#include <array>
#include <cstring>
#include <random>

#include "core/common/le_bytes.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "test/ins/census.hpp"
#include "test/ins/sample_stream.hpp"
#include "test/support/alloc_counter.hpp"

namespace nv = terrastat::hal::novatel;
using terrastat::test::inspvax_stream;
using terrastat::test::run_census;
using terrastat::test::sample_header;
using terrastat::test::sample_pva;

namespace {

std::vector<nv::Message> decode_all(std::span<const std::byte> s, std::size_t chunk = 0) {
  std::vector<nv::Message> out;
  run_census(
      s, [&](const nv::Message& m) { out.push_back(m); }, chunk);
  return out;
}

}  // namespace

TEST_CASE("INSPVAX encode -> frame -> decode round trip", "[ins]") {
  const nv::InsPva in = sample_pva(7);
  std::array<std::byte, nv::kInsPvaXFrameBytes> buf{};
  const std::size_t n = nv::encode_inspvax(sample_header(7), in, buf);
  REQUIRE(n == 158);
  const auto msgs = decode_all(std::span(buf).first(n));
  REQUIRE(msgs.size() == 1);
  CHECK(msgs[0].header.message_id == 1465);
  CHECK(msgs[0].header.ms_of_week == 100'350U);
  CHECK(msgs[0].header.time_status == 180);
  const auto& out = std::get<nv::InsPva>(msgs[0].body);
  CHECK(out.latitude_deg == in.latitude_deg);
  CHECK(out.longitude_deg == in.longitude_deg);
  CHECK(out.height_m == in.height_m);
  CHECK(out.undulation_m == in.undulation_m);
  CHECK(out.azimuth_deg == in.azimuth_deg);
  CHECK(out.pitch_deg == in.pitch_deg);
  CHECK(out.sigma == in.sigma);
  CHECK(out.position_type == 56);
  CHECK(out.extended_status == 0x1234U);
  CHECK(out.seconds == Approx(100.35));
  CHECK(
      std::array<std::byte, 4>{buf[0], buf[1], buf[2], buf[3]} ==
      std::array<std::byte, 4>{std::byte{0xAA}, std::byte{0x44}, std::byte{0x12}, std::byte{0x1C}});
}

TEST_CASE("INSPVAS (short header) and INSSTDEV round trips", "[ins]") {
  nv::InsPva in = sample_pva(3);
  in.week = 2200;
  in.seconds = 100.15;
  std::array<std::byte, nv::kInsPvaSFrameBytes + nv::kInsStdevFrameBytes> buf{};
  const std::size_t a = nv::encode_inspvas(sample_header(3), in, buf);
  nv::InsStdev sd;
  sd.sigma = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  sd.extended_status = 0x26000005U;
  sd.time_since_update_s = 3;
  const std::size_t b = nv::encode_insstdev(sample_header(4), sd, std::span(buf).subspan(a));
  REQUIRE(a == 104);
  REQUIRE(b == 84);
  const auto msgs = decode_all(std::span(buf).first(a + b), 5);
  REQUIRE(msgs.size() == 2);
  CHECK(msgs[0].header.short_header);
  const auto& p = std::get<nv::InsPva>(msgs[0].body);
  CHECK(p.week == 2200);
  CHECK(p.seconds == 100.15);
  CHECK(p.roll_deg == in.roll_deg);
  CHECK(p.ins_status == 3);
  const auto& s = std::get<nv::InsStdev>(msgs[1].body);
  CHECK(s.sigma == sd.sigma);
  CHECK(s.extended_status == 0x26000005U);
  CHECK(s.time_since_update_s == 3);
  CHECK(nv::encode_inspvax(sample_header(0), in, std::span(buf).first(100)) == 0);
}

TEST_CASE("framer: garbage between frames loses nothing", "[ins]") {
  std::vector<std::size_t> offsets;
  const auto clean = inspvax_stream(50, &offsets);
  std::vector<std::byte> dirty;
  std::mt19937 rng(42);
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    // Junk that looks like the start of frames: sync bytes, '#' (0x23), partial headers.
    for (const int b : {0xAA, 0x44, 0x12, 0x1C, 0xAA, 0xAA, 0x44, 0x13, 0x05, 0x23, 0x58, 0x00}) {
      dirty.push_back(static_cast<std::byte>(b));
    }
    for (int k = 0; k < static_cast<int>(rng() % 40); ++k) {
      dirty.push_back(static_cast<std::byte>(rng() & 0xFFU));
    }
    const std::size_t end = i + 1 < offsets.size() ? offsets[i + 1] : clean.size();
    dirty.insert(dirty.end(), clean.begin() + static_cast<std::ptrdiff_t>(offsets[i]),
                 clean.begin() + static_cast<std::ptrdiff_t>(end));
  }
  const auto c = run_census(dirty);
  CHECK(c.by_name.at("1465") == 50);
  CHECK(c.decode.ok == 50);
  CHECK(c.framer.garbage_bytes + c.framer.text_bytes > 50 * 12 - 1);
}

TEST_CASE("framer: absurd length is rejected at once, in-bounds bad length recovers", "[ins]") {
  auto s = inspvax_stream(3);
  std::vector<std::byte> huge(s.begin(), s.begin() + 158);
  terrastat::le::put_u16(huge, 8, 0xFFFF);  // body length far past any sane size
  huge.insert(huge.end(), s.begin() + 158, s.end());
  nv::Framer framer;
  nv::Frame frame;
  framer.write(std::span(huge).first(158 + 158));  // no more than the bad and one good frame
  REQUIRE(framer.next(frame));  // the good one comes out without waiting for 64 KiB
  CHECK(framer.stats().length_errors == 1);

  auto t = inspvax_stream(40);
  terrastat::le::put_u16(t, 8, 3000);  // plausible but wrong: waits, then CRC fails
  const auto c = run_census(t);
  CHECK(c.by_name.at("1465") == 39);
  CHECK(c.framer.crc_errors >= 1);
}

TEST_CASE("framer: truncated stream counts the tail", "[ins]") {
  const auto s = inspvax_stream(5);
  const auto c = run_census(std::span(s).first(s.size() - 20));
  CHECK(c.by_name.at("1465") == 4);
  CHECK(c.framer.truncated_bytes == 158 - 20);
}

TEST_CASE("framer: random bytes and 1 % bit flips are counted, never crash", "[ins]") {
  std::mt19937 rng(7);
  std::vector<std::byte> noise(1 << 20);
  for (auto& b : noise) {
    b = static_cast<std::byte>(rng() & 0xFFU);
  }
  const auto c = run_census(noise);
  CHECK(c.decode.ok == 0);
  CHECK(c.framer.garbage_bytes + c.framer.text_bytes + c.framer.truncated_bytes +
            c.framer.crc_errors + c.framer.length_errors + c.framer.ascii_format_errors >
        0);

  auto s = inspvax_stream(2000);
  std::size_t flipped_bytes = 0;
  for (auto& b : s) {
    if (rng() % 100 == 0) {
      b ^= static_cast<std::byte>(1U << (rng() % 8));
      ++flipped_bytes;
    }
  }
  std::size_t decoded = 0;
  const auto f = run_census(s, [&](const nv::Message& m) {
    // Whatever survives passed the CRC, so it must be one of the frames we sent.
    const auto& p = std::get<nv::InsPva>(m.body);
    const int i = static_cast<int>((m.header.ms_of_week - 100'000U) / 50U);
    CHECK(p.latitude_deg == sample_pva(i).latitude_deg);
    ++decoded;
  });
  CHECK(flipped_bytes > 2000);
  CHECK(f.framer.crc_errors > 100);
  CHECK(decoded > 100);
  CHECK(decoded < 2000);
}

TEST_CASE("framing and decoding allocate nothing", "[ins]") {
  const auto s = inspvax_stream(200);
  nv::Framer framer;
  nv::Frame frame;
  nv::Message msg;
  nv::DecodeStats stats;
  terrastat::test::AllocationScope scope;
  std::span<const std::byte> rest(s);
  while (!rest.empty()) {
    rest = rest.subspan(framer.write(rest.first(std::min<std::size_t>(rest.size(), 333))));
    while (framer.next(frame)) {
      stats.count(nv::decode(frame, msg));
    }
  }
  CHECK(scope.count() == 0);
  CHECK(stats.ok == 200);
}
