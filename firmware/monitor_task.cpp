#include "firmware/monitor_task.hpp"

#include <algorithm>
#include <cstdio>
#include <string_view>

#include "firmware/run_state.hpp"
#include "firmware/summary_format.hpp"

namespace terrastat::firmware {
namespace {

// The health lines, into the run's fixed buffer (truncated to it); their length.
std::size_t format_healthy(RunState& r, std::uint64_t misses) noexcept {
  const int n = std::snprintf(r.notify_text.data(), r.notify_text.size(),
                              "WATCHDOG=1\nSTATUS=healthy: no task late, %llu deadline misses in "
                              "the last interval, %llu since start",
                              u64(r.gate.last_window_misses()), u64(misses));
  return n > 0 ? std::min(static_cast<std::size_t>(n), r.notify_text.size() - 1) : 0;
}

std::size_t format_unhealthy(RunState& r, std::uint32_t late) noexcept {
  std::size_t len = 0;
  const auto advance = [&](int n) {
    if (n > 0) {
      len = std::min(len + static_cast<std::size_t>(n), r.notify_text.size() - 1);
    }
  };
  advance(std::snprintf(r.notify_text.data(), r.notify_text.size(),
                        "STATUS=UNHEALTHY, watchdog ping withheld: %llu deadline misses in the "
                        "last interval, %u tasks late:",
                        u64(r.gate.last_window_misses()), late));
  for (std::size_t i = 0; i < r.exec->table().size(); ++i) {  // bounded: the task table
    if (r.watch.late(i)) {
      const std::string_view name = r.exec->table()[i].name_view();
      advance(std::snprintf(r.notify_text.data() + len, r.notify_text.size() - len, " %.*s",
                            static_cast<int>(name.size()), name.data()));
    }
  }
  return len;
}

// The monitor's systemd beat: formatted into the run's fixed buffer, one non-blocking send;
// stops at shutdown, so STOPPING=1 is the last word.
void watchdog_beat(RunState& r, TimeNs now_ns) noexcept {
  if (r.notify == nullptr || r.shutdown.load(std::memory_order_acquire)) {
    return;
  }
  const std::uint64_t misses = audit_totals(*r.exec).misses;
  const std::uint32_t late = r.watch.late_now();
  const WatchdogBeat beat = r.gate.pass(now_ns, misses, late);
  if (beat == WatchdogBeat::kNotDue) {
    return;
  }
  const std::size_t len =
      beat == WatchdogBeat::kPing ? format_healthy(r, misses) : format_unhealthy(r, late);
  if (len > 0) {
    (void)r.notify->send(std::string_view(r.notify_text.data(), len));  // failures counted
  }
}

}  // namespace

void monitor_entry(void* ctx, const sched::JobContext&) noexcept {
  RunState& r = *static_cast<RunState*>(ctx);
  if (r.exec != nullptr) {
    (void)r.watch.check(*r.exec, sched::Executive::now_ns());
    if (r.gpio != nullptr) {
      // Inhibit edges in; the heartbeat only while no task is late and none missed.
      r.gpio->monitor_tick(sched::Executive::now_ns(), r.watch.late_now(),
                           audit_totals(*r.exec).misses);
    }
    // The first map late episode: how long after its deadline the monitor saw it.
    const auto map = static_cast<std::size_t>(TaskId::kMap);
    if (r.map_late_detection_ns < 0 && r.watch.late(map)) {
      r.map_late_detection_ns = r.watch.detected_ns(map) -
                                (r.watch.late_release_ns(map) + r.exec->table()[map].deadline_ns);
    }
    watchdog_beat(r, sched::Executive::now_ns());
  }
}

}  // namespace terrastat::firmware
