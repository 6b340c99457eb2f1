#include <catch2/catch.hpp>

#include <limits>

#include "hal/ins/time_base.hpp"

namespace ins = terrastat::hal::ins;
using terrastat::kNsPerMs;
using terrastat::kNsPerS;
using terrastat::TimeNs;

TEST_CASE("GPS week and seconds to nanoseconds", "[ins]") {
  CHECK(ins::gps_time_ns(0, 0.0) == 0);
  CHECK(ins::gps_time_ns(1820, 160205.9) == 1820LL * 604800 * kNsPerS + 160205900LL * kNsPerMs);
  CHECK(ins::gps_time_ns(1264, 144088.002284950) == 1264LL * 604800 * kNsPerS + 144088002284950LL);
  CHECK_FALSE(ins::gps_time_ns(1820, 604800.0));
  CHECK_FALSE(ins::gps_time_ns(1820, -1.0));
  CHECK_FALSE(ins::gps_time_ns(1820, std::numeric_limits<double>::quiet_NaN()));
  // Corrupt weeks (found by ins_fuzz: 875444530 overflowed int64 nanoseconds).
  CHECK_FALSE(ins::gps_time_ns(875'444'530U, 1.0));
  CHECK_FALSE(ins::gps_time_from_ms(65535, 0));
  CHECK_FALSE(ins::gps_time_from_ms(1820, 604'800'000U));
  CHECK(ins::gps_time_from_ms(1820, 160'205'900U) ==
        1820LL * 604800 * kNsPerS + 160205900LL * kNsPerMs);
}

TEST_CASE("GPS-host mapping takes the least-delayed message", "[ins]") {
  ins::GpsHostClock clock;
  const TimeNs host0 = 5'000 * kNsPerS;  // host monotonic is unrelated to GPS time
  const TimeNs gps0 = 1'300'000'000 * kNsPerS;
  CHECK_FALSE(clock.gps_from_host(host0));
  const TimeNs delays[] = {7, 3, 12, 4, 9};
  for (int i = 0; i < 5; ++i) {
    const TimeNs gps = gps0 + TimeNs{i} * 50 * kNsPerMs;
    clock.observe_message(gps, host0 + (gps - gps0) + delays[i] * kNsPerMs);
  }
  const TimeNs now = host0 + 250 * kNsPerMs;
  REQUIRE(clock.offset(now));
  CHECK(*clock.offset(now) == host0 - gps0 + 3 * kNsPerMs);
  CHECK(*clock.gps_from_host(now) == gps0 + 247 * kNsPerMs);
  CHECK(*clock.host_from_gps(gps0 + 247 * kNsPerMs) == now);
  // A message claiming to be 2 s old is a bad stamp, not evidence.
  clock.observe_message(gps0 + 300 * kNsPerMs - 2 * kNsPerS, host0 + 300 * kNsPerMs);
  CHECK(clock.stats().rejected_latency == 1);
  CHECK(*clock.offset(now) == host0 - gps0 + 3 * kNsPerMs);
  // Silence for longer than max_age: no mapping rather than a stale one.
  CHECK_FALSE(clock.gps_from_host(host0 + 10 * kNsPerS));
}

TEST_CASE("a PPS edge pins the mapping to the whole second", "[ins]") {
  ins::GpsHostClock clock;
  const TimeNs host0 = 77 * kNsPerS;
  const TimeNs gps0 = 1'300'000'000 * kNsPerS + 400 * kNsPerMs;
  clock.observe_message(gps0, host0 + 20 * kNsPerMs);  // 20 ms transport delay
  // The edge of GPS second gps0 + 0.6 s happens at host0 + 600 ms + 1 ms (interrupt latency).
  REQUIRE(clock.observe_pps(host0 + 601 * kNsPerMs));
  CHECK(*clock.gps_from_host(host0 + 601 * kNsPerMs) == gps0 + 600 * kNsPerMs);
  CHECK(clock.stats().pps_edges == 1);
  ins::GpsHostClock empty;
  CHECK_FALSE(empty.observe_pps(host0));
  CHECK(empty.stats().pps_rejected == 1);
}

TEST_CASE("UTC calendar time to GPS time", "[ins]") {
  // The GPS epoch itself, and 2017-01-01, when GPS - UTC became 18 s: GPS week 1930,
  // Sunday 00:00:18 GPS = 1930 weeks exactly + 18 s.
  CHECK(*ins::gps_from_utc(1980, 1, 6, 0, 0) == 0);
  CHECK(*ins::gps_from_utc(2017, 1, 1, 0, 18) == 1930LL * 604800 * kNsPerS + 18 * kNsPerS);
  CHECK_FALSE(ins::gps_from_utc(2017, 13, 1, 0, 18));
  CHECK_FALSE(ins::gps_from_utc(1979, 12, 31, 0, 0));
}

TEST_CASE("time base: absurd week numbers are refused, not overflowed", "[ins][time]") {
  // Found by the ins fuzz target: a CRC-valid log with a huge week overflowed int64 ns.
  CHECK(ins::gps_time_ns(ins::kMaxGpsWeek, 604799.0).has_value());
  CHECK_FALSE(ins::gps_time_ns(ins::kMaxGpsWeek + 1, 0.0).has_value());
  CHECK_FALSE(ins::gps_time_ns(UINT32_MAX, 0.0).has_value());
  CHECK_FALSE(ins::gps_time_from_ms(UINT32_MAX, 0).has_value());
  CHECK(*ins::gps_time_ns(ins::kMaxGpsWeek, 604799.0) > 0);  // still inside int64 nanoseconds
}
