#pragma once
// Proleptic Gregorian calendar dates as day counts (H. Hinnant's days_from_civil algorithm,
// exact integer arithmetic). The one implementation for every date field we parse: NMEA
// $GPRMC (Velodyne position packets) and the NovAtel TIME log.
#include <cstdint>

namespace terrastat {

// Days from 1970-01-01 to year-month-day; month in [1, 12], day in [1, 31] (not checked
// against the month's length: callers validate their fields).
constexpr std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) noexcept {
  y -= m <= 2 ? 1 : 0;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned mp = m > 2 ? m - 3 : m + 9;
  const unsigned doy = (153 * mp + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

// The GPS epoch, 1980-01-06, in those days.
inline constexpr std::int64_t kGpsEpochDays = days_from_civil(1980, 1, 6);
static_assert(kGpsEpochDays == 3657);

}  // namespace terrastat
