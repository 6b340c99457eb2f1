// NMEA 2000 fast packets and the INS CAN messages, on byte buffers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "hal/ins/attitude.hpp"
#include "hal/ins/ins_can.hpp"
#include "hal/ins/ins_gate.hpp"
#include "test/support/alloc_counter.hpp"

namespace ins = terrastat::hal::ins;
namespace n2k = terrastat::hal::n2k;
using terrastat::kNsPerMs;
using terrastat::hal::CanFrame;

namespace {

// Little-endian field into a payload sized up front.
void put(std::vector<std::uint8_t>& v, std::size_t at, std::int64_t value, std::size_t n) {
  REQUIRE(at + n <= v.size());
  for (std::size_t i = 0; i < n; ++i) {
    v[at + i] = static_cast<std::uint8_t>((static_cast<std::uint64_t>(value) >> (8 * i)) & 0xFF);
  }
}

std::vector<CanFrame> frames_of(std::uint32_t pgn, std::uint8_t seq,
                                const std::vector<std::uint8_t>& payload, std::uint8_t src = 0x80) {
  std::vector<CanFrame> out(40);
  const auto n =
      n2k::encode_fast_packet({.priority = 7, .pgn = pgn, .source = src}, seq, payload, out);
  out.resize(n);
  return out;
}

constexpr double kLatLon = 180.0 / 549755813888.0;

std::vector<std::uint8_t> inspvacmp(double seconds, double lat, double lon, double az) {
  std::vector<std::uint8_t> p(34);
  put(p, 0, std::llround(seconds * 1000), 4);
  put(p, 4, 3, 1);   // INS_SOLUTION_GOOD
  put(p, 5, 56, 1);  // INS_RTKFIXED
  put(p, 6, std::llround(lat / kLatLon), 5);
  put(p, 11, std::llround(lon / kLatLon), 5);
  put(p, 16, std::llround(250.1234 / 1e-4), 4);
  put(p, 20, 500, 2);   // vN 1.0 m/s
  put(p, 22, -250, 2);  // vE -0.5 m/s
  put(p, 24, 0, 2);
  put(p, 26, 150, 2);   // roll 1.5 deg
  put(p, 28, -200, 2);  // pitch -2 deg
  put(p, 30, std::llround(az * 100), 2);
  put(p, 32, -3, 2);
  return p;
}

std::vector<std::uint8_t> inspvasdcmp(std::uint16_t week, double seconds) {
  std::vector<std::uint8_t> p(31);
  put(p, 0, week, 2);
  put(p, 2, std::llround(seconds * 1000), 4);
  for (int i = 0; i < 6; ++i) {
    put(p, 6 + 2 * static_cast<std::size_t>(i), std::int64_t{10} * (i + 1),
        2);  // 0.010 .. 0.060 m(/s)
  }
  for (int i = 6; i < 9; ++i) {
    put(p, 6 + 2 * static_cast<std::size_t>(i), std::int64_t{5} * (i - 5),
        2);  // 0.05 0.10 0.15 deg
  }
  put(p, 24, 1, 1);
  put(p, 25, 56, 1);
  put(p, 26, 0x13000045, 4);
  put(p, 30, 0, 1);
  return p;
}

}  // namespace

TEST_CASE("J1939 identifiers: canboat's 127257 example", "[ins][can]") {
  // canboat.dbc: BO_ 2582714878 (0x99F119FE, bit 31 = extended flag) PGN_127257_attitude.
  const auto id = n2k::parse_j1939_id(0x99F119FEU & 0x1FFFFFFFU);
  CHECK(id.priority == 6);
  CHECK(id.pgn == 127257U);
  CHECK(id.source == 0xFE);
  CHECK(n2k::make_j1939_id(id) == (0x99F119FEU & 0x1FFFFFFFU));
  const auto pdu1 = n2k::parse_j1939_id(
      n2k::make_j1939_id({.priority = 3, .pgn = 0xEA00, .source = 1, .destination = 0x22}));
  CHECK(pdu1.pgn == 0xEA00U);
  CHECK(pdu1.destination == 0x22);
}

TEST_CASE("fast packet reassembly and its sequence checks", "[ins][can]") {
  std::vector<std::uint8_t> payload(34);
  for (std::size_t i = 0; i < payload.size(); ++i) {
    payload[i] = static_cast<std::uint8_t>(i * 7);
  }
  const auto f = frames_of(130816, 3, payload);
  REQUIRE(f.size() == 5);  // 6 + 4 * 7 >= 34
  CHECK(f[0].data[0] == 0x60);
  CHECK(f[0].data[1] == 34);
  n2k::FastPacketAssembler a;
  n2k::FastPacketMessage m;
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK_FALSE(a.push(f[i], 0, m));
  }
  REQUIRE(a.push(f[4], 0, m));
  CHECK(m.pgn == 130816U);
  CHECK(m.source == 0x80);
  CHECK(std::equal(m.payload.begin(), m.payload.end(), payload.begin(), payload.end()));

  // A lost frame aborts the message; the next one still assembles.
  a.push(f[0], 0, m);
  a.push(f[1], 0, m);
  CHECK_FALSE(a.push(f[3], 0, m));
  CHECK(a.stats().sequence_errors == 1);
  CHECK_FALSE(a.push(f[4], 0, m));
  CHECK(a.stats().orphan == 1);
  // A frame from another sequence counter in the middle.
  const auto g = frames_of(130816, 4, payload);
  a.push(f[0], 0, m);
  CHECK_FALSE(a.push(g[1], 0, m));
  CHECK(a.stats().sequence_errors == 2);
  // A new start before completion restarts; interleaved sources do not disturb each other.
  const auto h = frames_of(130816, 5, payload, 0x81);
  a.push(g[0], 0, m);
  a.push(g[0], 0, m);
  CHECK(a.stats().restarted == 1);
  int done = 0;
  for (std::size_t i = 0; i < 5; ++i) {
    done += i > 0 && a.push(g[i], 0, m) ? 1 : 0;
    done += a.push(h[i], 0, m) ? 1 : 0;
  }
  CHECK(done == 2);
  // Stale partial messages are dropped.
  a.push(f[0], 0, m);
  CHECK_FALSE(a.push(f[1], 2 * terrastat::kNsPerS, m));
  CHECK(a.stats().stale == 1);
  CanFrame std11 = f[0];
  std11.extended = false;
  CHECK_FALSE(a.push(std11, 0, m));
  CHECK(a.stats().not_extended == 1);
}

TEST_CASE("INSPVACMP + INSPVASDCMP decode to an INS sample the gate accepts", "[ins][can]") {
  const double lat = 43.404089457666146;
  const double lon = -80.47024696703758;
  const auto cmp = inspvacmp(160205.9, lat, lon, 94.2);
  const auto c = ins::decode_inspvacmp(cmp);
  REQUIRE(c);
  CHECK(c->latitude_deg == Approx(lat).margin(kLatLon));
  CHECK(c->longitude_deg == Approx(lon).margin(kLatLon));
  CHECK(c->height_m == Approx(250.1234).margin(1e-9));
  CHECK(c->north_mps == Approx(1.0));
  CHECK(c->east_mps == Approx(-0.5));
  CHECK(c->pitch_deg == Approx(-2.0));
  CHECK(c->azimuth_deg == Approx(94.2));

  ins::InsCanDecoder dec;
  ins::InsSample s;
  bool got = false;
  const auto first = frames_of(130816, 0, cmp);
  const auto sd_frames = frames_of(130817, 1, inspvasdcmp(1820, 160205.0));
  {
    // The decoder's periodic path allocates nothing (a separate decoder, same frames).
    ins::InsCanDecoder probe;
    ins::InsSample out;
    terrastat::test::AllocationScope scope;
    for (int rep = 0; rep < 50; ++rep) {
      for (const auto& fr : sd_frames) {
        probe.push(fr, 0, out);
      }
      for (const auto& fr : first) {
        probe.push(fr, 0, out);
      }
    }
    CHECK(scope.count() == 0);
    CHECK(probe.stats().samples == 50);
  }
  for (const auto& fr : first) {
    got = dec.push(fr, 0, s) || got;
  }
  CHECK_FALSE(got);  // no week yet
  CHECK(dec.stats().waiting_for_week == 1);
  for (const auto& fr : sd_frames) {
    dec.push(fr, 0, s);
  }
  for (const auto& fr : frames_of(130816, 2, inspvacmp(160206.0, lat, lon, 94.2))) {
    got = dec.push(fr, 0, s) || got;
  }
  REQUIRE(got);
  CHECK(s.t_gps_ns == (1820LL * 604800 + 160206) * terrastat::kNsPerS);
  CHECK(s.has_sigma);
  CHECK(s.sigma[0] == Approx(0.010F));
  CHECK(s.sigma[8] == Approx(0.15F));

  ins::PoseHistory history({});
  ins::InsGate gate({}, history);
  REQUIRE(gate.on_sample(s) == ins::GateResult::kAccepted);
  CHECK(history.newest().yaw == Approx((90.0 - 94.2) * std::numbers::pi / 180.0));
  CHECK(history.newest().sigma.yaw == Approx(0.15 * std::numbers::pi / 180.0).epsilon(1e-6));
}

TEST_CASE("NMEA 2000 127257 attitude paired with 129029 position", "[ins][can]") {
  std::vector<std::uint8_t> gnss(43);
  put(gnss, 0, 1, 1);
  put(gnss, 1, 20000, 2);
  put(gnss, 3, 123456789, 4);
  put(gnss, 7, static_cast<std::int64_t>(51.15 * 1e16), 8);
  put(gnss, 15, static_cast<std::int64_t>(-114.03 * 1e16), 8);
  put(gnss, 23, 1080'500'000, 8);  // 1080.5 m
  put(gnss, 31, (4 << 4) | 1, 1);  // RTK fixed, GPS
  put(gnss, 42, 0, 1);
  std::vector<std::uint8_t> att(8);
  put(att, 0, 1, 1);
  put(att, 1, 15708, 2);  // yaw 1.5708 rad = 90 deg: heading east
  put(att, 3, -349, 2);   // pitch -0.0349 rad
  put(att, 5, 175, 2);    // roll 0.0175 rad
  put(att, 7, 0xFF, 1);

  ins::InsCanDecoder dec;
  ins::InsSample s;
  CanFrame single{};
  single.id = n2k::make_j1939_id({.priority = 2, .pgn = 127257, .source = 0x10});
  single.extended = true;
  single.len = 8;
  std::copy(att.begin(), att.end(), single.data.begin());
  CHECK_FALSE(dec.push(single, 0, s));
  CHECK(dec.stats().unpaired == 1);
  for (const auto& fr : frames_of(129029, 0, gnss, 0x10)) {
    dec.push(fr, 100 * kNsPerMs, s);
  }
  REQUIRE(dec.push(single, 150 * kNsPerMs, s));
  CHECK(s.latitude_deg == Approx(51.15));
  CHECK(s.longitude_deg == Approx(-114.03));
  CHECK(s.height_ellipsoid_m == Approx(1080.5));
  CHECK(s.azimuth_deg == Approx(90.0).margin(0.01));
  CHECK(s.ins_status == 3);
  CHECK(s.t_gps_ns == 150 * kNsPerMs);
  CHECK_FALSE(dec.push(single, 400 * kNsPerMs, s));  // position now too old
  CHECK(dec.stats().unpaired == 2);
  CHECK(ins::attitude_from_novatel(s.roll_deg, s.pitch_deg, s.azimuth_deg).yaw ==
        Approx(0.0).margin(1e-4));
}
