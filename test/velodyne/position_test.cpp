// Position packet and $GPRMC, against hand-computed values (the top-of-hour rule is tested
// once, in test/core/top_of_hour_test.cpp).
#include <catch2/catch.hpp>

#include <string>

#include "hal/velodyne/encoder.hpp"
#include "hal/velodyne/position_packet.hpp"

using namespace terrastat;
using namespace terrastat::hal::velodyne;

namespace {
constexpr TimeNs kHour = 3600 * kNsPerS;
}

TEST_CASE("GPRMC sentences give UTC, position and validity", "[velodyne]") {
  NmeaError e{};
  // 2016-01-21 = 16821 days after 1970-01-01.
  // Checksum 0x44 = XOR of the characters between '$' and '*' (computed independently).
  const auto nock =
      parse_gprmc("$GPRMC,101530.50,A,3649.7500,N,00224.4500,W,000.0,045.0,210116,,,A*44", &e);
  REQUIRE(nock);
  CHECK(nock->valid);
  CHECK(nock->utc_ns == ((16821LL * 24 + 10) * 3600 + 15LL * 60 + 30) * kNsPerS + 500 * kNsPerMs);
  CHECK(nock->latitude_deg == Approx(36.0 + 49.75 / 60.0));
  CHECK(nock->longitude_deg == Approx(-(2.0 + 24.45 / 60.0)));
  CHECK(nock->course_deg == Approx(45.0));
  CHECK_FALSE(parse_gprmc("$GPGGA,101530,3649.75,N", &e));
  CHECK(e == NmeaError::kNotRmc);
  CHECK_FALSE(parse_gprmc("$GPRMC,101530.50,A,3649.7500,N,00224.4500,W,0,0,210116,,,A*00", &e));
  CHECK(e == NmeaError::kBadChecksum);
  CHECK_FALSE(parse_gprmc("$GPRMC,251530.50,A,3649.7500,N,00224.4500,W,0,0,210116", &e));
  CHECK(e == NmeaError::kMalformed);
  // velodyne_fuzz: a latitude of 3.9e77 made the degree cast undefined (UBSan); it and a
  // negative or over-range ddmm value are malformed.
  for (const char* lat :
       {"3888888888888888888888888888888888888888888888888888888888888888649.7458", "-3649.7500",
        "18100.0000", "nan"}) {
    INFO(lat);
    const std::string s = std::string("$GPRMC,101530.50,A,") + lat + ",N,00224.4500,W,0,0,210116";
    CHECK_FALSE(parse_gprmc(s, &e));
  }
}

TEST_CASE("make_gprmc writes sentences that parse back", "[velodyne]") {
  std::array<char, 100> buf{};
  const TimeNs t = ((16821LL * 24 + 23) * 3600 + 59LL * 60 + 59) * kNsPerS + 250 * kNsPerMs;
  const std::string_view s = make_gprmc(t, -33.5, 151.25, true, buf);
  NmeaError e{};
  const auto r = parse_gprmc(s, &e);
  REQUIRE(r);
  CHECK(r->utc_ns == t);
  CHECK(r->latitude_deg == Approx(-33.5).margin(1e-6));
  CHECK(r->longitude_deg == Approx(151.25).margin(1e-6));
}

TEST_CASE("position packets round-trip and reject malformed fields", "[velodyne]") {
  const TimeNs t = 5 * kHour + 1234 * kNsPerS + 567'000;
  auto bytes = encode_position_packet(t, PpsStatus::kLocked, "$GPRMC,x");
  PositionError e{};
  const auto p = parse_position_packet(bytes, &e);
  REQUIRE(p);
  CHECK(p->toh_us == 1'234'000'567U);
  CHECK(p->pps == PpsStatus::kLocked);
  CHECK(p->sentence() == "$GPRMC,x");
  bytes[kPosPpsOffset] = 7;
  CHECK_FALSE(parse_position_packet(bytes, &e));
  CHECK(e == PositionError::kBadPps);
  CHECK_FALSE(parse_position_packet(std::span<const std::uint8_t>(bytes).first(511), &e));
  CHECK(e == PositionError::kWrongSize);
  store_le32(bytes.data() + kPosStampOffset, 3'600'000'000U);
  bytes[kPosPpsOffset] = 0;
  CHECK_FALSE(parse_position_packet(bytes, &e));
  CHECK(e == PositionError::kStampOutOfRange);
}
