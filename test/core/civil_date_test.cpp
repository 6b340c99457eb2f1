// The one days_from_civil (core/common/civil_date.hpp): hand-checked dates, and every day
// over four centuries one more than the day before (month lengths and leap-year rule written
// out independently here).
#include <catch2/catch.hpp>

#include <cstdint>

#include "core/common/civil_date.hpp"

TEST_CASE("days_from_civil against known dates", "[time]") {
  // Hand-checked: the epoch, the GPS epoch (3657 days: 10 years with 2 leap days + 5 days),
  // 2000-03-01 (the first day after a 400-year leap day), and a day before the epoch.
  CHECK(terrastat::days_from_civil(1970, 1, 1) == 0);
  CHECK(terrastat::days_from_civil(1980, 1, 6) == 3657);
  CHECK(terrastat::days_from_civil(2000, 3, 1) - terrastat::days_from_civil(2000, 2, 28) == 2);
  CHECK(terrastat::days_from_civil(1969, 12, 31) == -1);
  // Consecutive days over four centuries differ by exactly one (month lengths, leap rule).
  std::int64_t prev = terrastat::days_from_civil(1899, 12, 31);
  const unsigned len[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  for (std::int64_t y = 1900; y < 2300; ++y) {
    const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
    for (unsigned m = 1; m <= 12; ++m) {
      const unsigned n = len[m - 1] + (m == 2 && leap ? 1 : 0);
      for (unsigned d = 1; d <= n; ++d) {
        const std::int64_t day = terrastat::days_from_civil(y, m, d);
        REQUIRE(day == prev + 1);
        prev = day;
      }
    }
  }
}
