// The one top-of-hour rule (core/common/top_of_hour.hpp), against
// hand-worked cases and an independent reference (nearest of three candidate hours found by
// a different modulo identity), with negative controls showing the sweep would catch a
// truncating division or a dropped/doubled leap-second offset.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>

#include "core/common/floor_div.hpp"
#include "core/common/top_of_hour.hpp"

using terrastat::floor_div;
using terrastat::kNsPerHour;
using terrastat::kNsPerMs;
using terrastat::kNsPerS;
using terrastat::kNsPerUs;
using terrastat::resolve_top_of_hour;
using terrastat::TimeNs;

namespace {

constexpr std::int32_t kGpsMinusUtc = 18;  // since 2017-01-01

// Independent reference: the UTC hour start by the ((a % b) + b) % b identity, then the
// candidate among the previous, same and next hour nearest to the reference; at exactly
// 1800 s the reference's own hour wins (the documented tie rule).
TimeNs reference_resolve(std::uint32_t toh_us, TimeNs ref, std::int32_t leap_s) {
  const TimeNs ref_utc = ref - TimeNs{leap_s} * kNsPerS;
  const TimeNs hour_start = ref_utc - (((ref_utc % kNsPerHour) + kNsPerHour) % kNsPerHour);
  TimeNs best = hour_start + TimeNs{toh_us} * kNsPerUs;
  for (const TimeNs shift : {-kNsPerHour, kNsPerHour}) {
    const TimeNs c = best + shift;
    if (std::llabs(c - ref_utc) < std::llabs(best - ref_utc) &&
        std::llabs(best - ref_utc) > kNsPerHour / 2) {
      best = c;
    }
  }
  return best + TimeNs{leap_s} * kNsPerS;
}

}  // namespace

TEST_CASE("top of hour on a UTC reference (Velodyne capture clock, GPRMC)", "[time]") {
  const TimeNs ref = 100 * kNsPerHour + 10 * kNsPerS;  // 10 s past an hour
  CHECK(*resolve_top_of_hour(5'000'000U, ref, 0) == 100 * kNsPerHour + 5 * kNsPerS);
  // A stamp of 59:50 with the reference at 00:10 belongs to the previous hour.
  CHECK(*resolve_top_of_hour(3'590'000'000U, ref, 0) == 100 * kNsPerHour - 10 * kNsPerS);
  // Reference at 59:55, stamp 00:03: next hour.
  CHECK(*resolve_top_of_hour(3'000'000U, 101 * kNsPerHour - 5 * kNsPerS, 0) ==
        101 * kNsPerHour + 3 * kNsPerS);
  // Exactly 1800 s away stays in the reference's hour; one second more goes to the other.
  CHECK(*resolve_top_of_hour(1'810'000'000U, ref, 0) == 100 * kNsPerHour + 1810 * kNsPerS);
  CHECK(*resolve_top_of_hour(1'811'000'000U, ref, 0) == 99 * kNsPerHour + 1811 * kNsPerS);
  // Before the epoch (a host clock that has not been set): still the nearest hour.
  CHECK(*resolve_top_of_hour(3'599'000'000U, -2 * kNsPerS, 0) == -kNsPerS);
}

TEST_CASE("top of hour on a GPS reference: UTC hours, result on the GPS scale", "[time]") {
  // Reference: the GPS time whose UTC reading is 10:00:05 on some day (hour index 400000).
  const TimeNs utc_10h = 400'000 * kNsPerHour;
  const TimeNs leap = kGpsMinusUtc * kNsPerS;
  const TimeNs ref = utc_10h + 5 * kNsPerS + leap;
  // Stamped 3599.9 s after the hour: sent at 09:59:59.9 UTC.
  CHECK(*resolve_top_of_hour(3'599'900'000U, ref, kGpsMinusUtc) == utc_10h - 100 * kNsPerMs + leap);
  CHECK(*resolve_top_of_hour(4'000'000U, ref, kGpsMinusUtc) == utc_10h + 4 * kNsPerS + leap);
  // Reference just before the UTC hour, stamp just after it.
  const TimeNs ref2 = utc_10h - 2 * kNsPerS + leap;
  CHECK(*resolve_top_of_hour(500'000U, ref2, kGpsMinusUtc) == utc_10h + 500 * kNsPerMs + leap);
  // The GPS reading 10:00:05 is UTC 09:59:47: a stamp of 59:50 is 3 s later, not 57 min
  // earlier, which is what ignoring the leap seconds would give.
  const TimeNs ref3 = utc_10h + 5 * kNsPerS;  // GPS scale
  CHECK(*resolve_top_of_hour(3'590'000'000U, ref3, kGpsMinusUtc) == ref3 + 3 * kNsPerS);
  CHECK(*resolve_top_of_hour(3'590'000'000U, ref3, 0) == ref3 - 15 * kNsPerS);
}

TEST_CASE("top of hour refuses a stamp that is not below one hour", "[time]") {
  CHECK_FALSE(resolve_top_of_hour(3'600'000'000U, kNsPerHour, 0));
  CHECK_FALSE(resolve_top_of_hour(0xFFFF'FFFFU, kNsPerHour, kGpsMinusUtc));
  CHECK(resolve_top_of_hour(3'599'999'999U, kNsPerHour, 0));
}

TEST_CASE("top of hour matches the independent reference over a sweep", "[time]") {
  std::mt19937_64 rng(16);
  std::uniform_int_distribution<TimeNs> ref_dist(-1000 * kNsPerHour, 1000 * kNsPerHour);
  std::uniform_int_distribution<std::uint32_t> toh_dist(0, 3'599'999'999U);
  int mismatches = 0;
  int truncation_would_differ = 0;  // negative control for floor → truncating division
  int leap_would_differ = 0;        // negative control for a dropped leap-second offset
  for (int i = 0; i < 20'000; ++i) {
    const TimeNs ref = ref_dist(rng);
    const std::uint32_t toh = toh_dist(rng);
    const std::int32_t leap = (i % 2 == 0) ? 0 : kGpsMinusUtc;
    const auto got = resolve_top_of_hour(toh, ref, leap);
    const TimeNs want = reference_resolve(toh, ref, leap);
    mismatches += (!got || *got != want) ? 1 : 0;
    // The resolved time is always within half an hour of the reference, on its scale.
    REQUIRE(got);
    REQUIRE(std::llabs(*got - ref) <= kNsPerHour / 2);
    const TimeNs ref_utc = ref - TimeNs{leap} * kNsPerS;
    const TimeNs trunc_start = (ref_utc / kNsPerHour) * kNsPerHour;
    const TimeNs floor_start = floor_div(ref_utc, kNsPerHour) * kNsPerHour;
    truncation_would_differ += trunc_start != floor_start ? 1 : 0;
    if (leap != 0) {
      leap_would_differ += reference_resolve(toh, ref, 0) != want ? 1 : 0;
    }
  }
  CHECK(mismatches == 0);
  // The sweep reaches the cases a mutated implementation gets wrong, so it could fail.
  CHECK(truncation_would_differ > 1000);
  CHECK(leap_would_differ > 10);
}
