#pragma once
// When the monitor may tell systemd "alive" (WATCHDOG=1): a ping is due every interval
// (half of $WATCHDOG_USEC) and is sent only if the executive was healthy over the interval
// that ends there:
//   healthy  <=>  no task late now (sched::TaskWatch: a job past its deadline, or one that
//                 could not start by it)  and  deadline misses in the interval <= max_misses
//                 (executive.watchdog_max_misses; default 0: any miss withholds the ping).
// An unhealthy interval withholds its ping: the gap to the next one is then a whole
// WatchdogSec, so systemd restarts the service (Restart=on-failure) — a stuck or overrun
// task is not hidden behind pings that a healthy monitor alone would keep sending. Each
// interval is judged on its own (the window restarts at each due time).
//
// OS-free, no allocation, no lock; the monitor task only (one writer).
#include <cstdint>

#include "core/common/time.hpp"

namespace terrastat::firmware {

enum class WatchdogBeat : std::uint8_t { kNotDue, kPing, kWithhold };

class WatchdogGate {
 public:
  // interval_ns 0: disabled (every pass kNotDue). The first ping is due at now_ns + interval.
  void start(TimeNs interval_ns, std::uint64_t max_misses, TimeNs now_ns,
             std::uint64_t misses_so_far) noexcept {
    interval_ns_ = interval_ns;
    max_misses_ = max_misses;
    next_due_ns_ = now_ns + interval_ns;
    window_misses0_ = misses_so_far;
  }

  // One monitor pass at CLOCK_MONOTONIC now_ns: the executive's cumulative deadline misses
  // (every task) and the number of tasks late at this pass.
  WatchdogBeat pass(TimeNs now_ns, std::uint64_t misses_total, std::uint32_t late_now) noexcept {
    if (interval_ns_ <= 0 || now_ns < next_due_ns_) {
      return WatchdogBeat::kNotDue;
    }
    last_window_misses_ = misses_total - window_misses0_;
    const bool healthy = late_now == 0 && last_window_misses_ <= max_misses_;
    window_misses0_ = misses_total;
    // The next due time on the interval's grid; a monitor that fell far behind restarts it.
    next_due_ns_ += interval_ns_;
    if (next_due_ns_ <= now_ns) {
      next_due_ns_ = now_ns + interval_ns_;
    }
    ++(healthy ? pings_ : withheld_);
    return healthy ? WatchdogBeat::kPing : WatchdogBeat::kWithhold;
  }

  [[nodiscard]] std::uint64_t pings() const noexcept { return pings_; }
  [[nodiscard]] std::uint64_t withheld() const noexcept { return withheld_; }
  // Deadline misses in the interval judged last.
  [[nodiscard]] std::uint64_t last_window_misses() const noexcept { return last_window_misses_; }

 private:
  TimeNs interval_ns_ = 0;
  std::uint64_t max_misses_ = 0;
  TimeNs next_due_ns_ = 0;
  std::uint64_t window_misses0_ = 0;
  std::uint64_t last_window_misses_ = 0;
  std::uint64_t pings_ = 0;
  std::uint64_t withheld_ = 0;
};

}  // namespace terrastat::firmware
