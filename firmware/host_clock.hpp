#pragma once
// The host's clocks, read in the domain types of pipeline/clock_domains.hpp: CLOCK_MONOTONIC
// (releases, the executive) and CLOCK_REALTIME (what the kernel stamps socket and CAN
// frames with). The one place terrastatd reads them besides the executive itself.
//
// Any thread, any time: clock_gettime through the vDSO makes no system call, never blocks,
// allocates nothing (safe on a task's periodic path).
#include <time.h>

#include "core/common/time.hpp"
#include "pipeline/clock_domains.hpp"

namespace terrastat::firmware {

inline TimeNs host_clock_ns(clockid_t id) noexcept {
  timespec ts{};
  (void)clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

inline pipeline::MonoNs host_monotonic_now() noexcept {
  return pipeline::MonoNs{host_clock_ns(CLOCK_MONOTONIC)};
}

inline pipeline::RealtimeNs host_realtime_now() noexcept {
  return pipeline::RealtimeNs{host_clock_ns(CLOCK_REALTIME)};
}

}  // namespace terrastat::firmware
