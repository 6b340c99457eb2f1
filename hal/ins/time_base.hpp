#pragma once
// GPS time and its relation to the host's monotonic clock.
//
// GPS time is int64 nanoseconds since the GPS epoch (1980-01-06 00:00:00 UTC, no leap
// seconds). The host clock (CLOCK_MONOTONIC) is mapped onto it by an offset estimated from
// INS messages: each message stamped with GPS time t_gps that the host received at t_host
// bounds offset = t_host - t_gps from above by the transport delay, so the smallest value
// over a recent window is the estimate. A PPS edge, when a GPIO driver delivers one, pins
// the offset to the edge directly and takes precedence while it is fresh.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

#include "core/common/time.hpp"

namespace terrastat::hal::ins {

inline constexpr TimeNs kNsPerWeek = 604'800 * kNsPerS;

// Weeks beyond this (year 2267) are corrupt fields; they would also overflow int64 ns.
inline constexpr std::uint32_t kMaxGpsWeek = 15'000;

// Week + seconds of week (as the INS logs give them) to GPS nanoseconds, rounded to 1 ns.
// nullopt for seconds outside [0, 604800), non-finite, or a week above kMaxGpsWeek.
std::optional<TimeNs> gps_time_ns(std::uint32_t week, double seconds_of_week) noexcept;
// The same from a binary header's week and milliseconds of week.
std::optional<TimeNs> gps_time_from_ms(std::uint32_t week, std::uint32_t ms_of_week) noexcept;

struct ClockMappingConfig {
  TimeNs max_age_ns = 5 * kNsPerS;         // no mapping once the last observation is older
  TimeNs pps_max_age_ns = 2 * kNsPerS;     // a PPS edge governs for this long
  TimeNs max_latency_ns = 500 * kNsPerMs;  // a message later than this is not evidence
};

struct ClockMappingStats {
  std::uint64_t observations = 0;
  std::uint64_t rejected_latency = 0;  // |t_host - t_gps - estimate| implausible
  std::uint64_t pps_edges = 0;
  std::uint64_t pps_rejected = 0;  // edge not within 0.5 s of a whole GPS second
};

class GpsHostClock {
 public:
  static constexpr std::size_t kWindow = 32;

  explicit GpsHostClock(const ClockMappingConfig& config = {}) noexcept : config_(config) {}

  // An INS message stamped t_gps_ns, received at host monotonic time t_host_ns.
  void observe_message(TimeNs t_gps_ns, TimeNs t_host_ns) noexcept;
  // A PPS edge captured at host time t_host_ns; the GPS second it marks is the whole
  // second nearest to the current mapping (so a mapping must exist).
  bool observe_pps(TimeNs t_host_ns) noexcept;

  [[nodiscard]] std::optional<TimeNs> gps_from_host(TimeNs t_host_ns) const noexcept;
  [[nodiscard]] std::optional<TimeNs> host_from_gps(TimeNs t_gps_ns) const noexcept;
  // Offset host - gps currently in use, if any, valid at host time `now_host_ns`.
  [[nodiscard]] std::optional<TimeNs> offset(TimeNs now_host_ns) const noexcept;
  [[nodiscard]] const ClockMappingStats& stats() const noexcept { return stats_; }

 private:
  ClockMappingConfig config_;
  ClockMappingStats stats_;
  std::array<TimeNs, kWindow> offsets_{};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  TimeNs last_host_ns_ = 0;
  TimeNs message_offset_ = 0;
  bool have_pps_ = false;
  TimeNs pps_host_ns_ = 0;
  TimeNs pps_offset_ = 0;
};

// UTC calendar time (as the TIME log or an NMEA $GPRMC gives it) to GPS nanoseconds;
// nullopt for an invalid date or time of day. ms_of_day may reach 86'400'999 on a leap second.
std::optional<TimeNs> gps_from_utc(int year, unsigned month, unsigned day, std::uint32_t ms_of_day,
                                   int gps_minus_utc_s) noexcept;

// Velodyne top-of-hour stamps resolve against GPS time with terrastat::resolve_top_of_hour
// (core/common/top_of_hour.hpp), scale_minus_utc_s = the GPS−UTC leap-second count.

}  // namespace terrastat::hal::ins
