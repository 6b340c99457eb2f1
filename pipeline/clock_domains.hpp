#pragma once
// The three clocks the firmware meets, as distinct types so they cannot be mixed by
// accident, and the one place where they are converted:
//   GpsNs       sensor data: lidar return times, INS solutions (GPS epoch, no leap seconds)
//   MonoNs      the executive's releases and deadlines (CLOCK_MONOTONIC)
//   RealtimeNs  kernel socket / CAN receive stamps and pcap record times (CLOCK_REALTIME,
//               UTC since the Unix epoch, leap seconds applied)
// Realtime ↔ GPS is a fixed offset plus the leap-second count; monotonic ↔ GPS is an offset
// that a live system estimates (hal/ins GpsHostClock from INS messages and PPS) and a
// replay fixes at start (the replay's clock is the data's own). OS-free.
#include <compare>
#include <cstdint>

#include "core/common/time.hpp"

namespace terrastat::pipeline {

struct GpsNs {
  TimeNs ns = 0;
  friend auto operator<=>(GpsNs, GpsNs) = default;
};
struct MonoNs {
  TimeNs ns = 0;
  friend auto operator<=>(MonoNs, MonoNs) = default;
};
struct RealtimeNs {
  TimeNs ns = 0;
  friend auto operator<=>(RealtimeNs, RealtimeNs) = default;
};

// Seconds from the Unix epoch (1970-01-01) to the GPS epoch (1980-01-06), both UTC.
inline constexpr TimeNs kUnixToGpsEpochNs = 315'964'800 * kNsPerS;
// GPS − UTC since 2017-01-01; configurable where it matters ([clock] leap_seconds).
inline constexpr int kDefaultLeapSeconds = 18;

constexpr GpsNs gps_from_realtime(RealtimeNs t, int leap_seconds) noexcept {
  return GpsNs{t.ns - kUnixToGpsEpochNs + static_cast<TimeNs>(leap_seconds) * kNsPerS};
}
constexpr RealtimeNs realtime_from_gps(GpsNs t, int leap_seconds) noexcept {
  return RealtimeNs{t.ns + kUnixToGpsEpochNs - static_cast<TimeNs>(leap_seconds) * kNsPerS};
}

// Monotonic ↔ GPS by an offset (gps = mono + offset). A replay sets it once so that the
// executive's epoch is the first datum's time; a live run updates it from the INS clock
// mapping on the INS task and publishes it to the others (the offset is one word).
class MonoGpsMap {
 public:
  constexpr MonoGpsMap() noexcept = default;
  constexpr explicit MonoGpsMap(TimeNs gps_minus_mono_ns) noexcept : offset_(gps_minus_mono_ns) {}
  [[nodiscard]] constexpr GpsNs to_gps(MonoNs t) const noexcept { return GpsNs{t.ns + offset_}; }
  [[nodiscard]] constexpr MonoNs to_mono(GpsNs t) const noexcept { return MonoNs{t.ns - offset_}; }
  [[nodiscard]] constexpr TimeNs offset_ns() const noexcept { return offset_; }

 private:
  TimeNs offset_ = 0;
};

}  // namespace terrastat::pipeline
