#pragma once
// The monitor task's body (threaded executive only; on the virtual clock its jobs find no
// executive and do nothing). Each job, on CLOCK_MONOTONIC:
//  - sched::TaskWatch: a task that is late (running past its deadline, or unable to start)
//    is seen within one monitor period, while it happens; the first map late episode's
//    detection delay is kept (RunState::map_late_detection_ns);
//  - GPIO roles: inhibit edges in, the heartbeat only while no task is late and none missed;
//  - systemd (watchdog_gate.hpp): WATCHDOG=1 with a health line when the interval just ended
//    was healthy, the health line alone (saying why) when it was not; nothing after shutdown,
//    so STOPPING=1 is the last word.
//
// Thread role: the monitor task only (the one writer of RunState's watch, gate,
// notify_text and map_late_detection_ns). No allocation, no lock, no blocking: the datagram
// is formatted into RunState::notify_text (truncated to it) and sent non-blocking, a failed
// send counted by the notifier. Reads the shutdown flag with acquire.
#include "sched/task.hpp"

namespace terrastat::firmware {

// ctx: the run's RunState.
void monitor_entry(void* ctx, const sched::JobContext& job) noexcept;

}  // namespace terrastat::firmware
