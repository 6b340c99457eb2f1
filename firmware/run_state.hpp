#pragma once
// What terrastatd's tasks share during one run (daemon_run.hpp): the pipeline, the sources,
// the clock mapping, the publishers and the monitor's state, each member with one writer
// (the comment says which task; the others read it, or read it only after the executive
// stopped). Built at start-up by daemon_run.cpp (make_run: the options copied in, pointers
// to objects the run owns elsewhere, the latency record reserved), then handed to the
// executive as every task's context; nothing in it allocates after that.
//
// Memory orders: gps_minus_mono and ins_status_bad are single words read relaxed (any
// recent value will do); shutdown is release (main) / acquire (cost task, monitor), so the
// tasks that see it also see everything main wrote before it.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/common/byte_io.hpp"
#include "core/common/time.hpp"
#include "firmware/can_publisher.hpp"
#include "firmware/cost_publisher.hpp"
#include "firmware/gpio_roles.hpp"
#include "firmware/input_source.hpp"
#include "firmware/sd_notify.hpp"
#include "firmware/task_set.hpp"
#include "firmware/watchdog_gate.hpp"
#include "pipeline/clock_domains.hpp"
#include "pipeline/stages.hpp"
#include "sched/executive.hpp"
#include "sched/task_watch.hpp"

namespace terrastat::firmware {

// Everything the tasks share. Each member has one writer: the comment says which task.
struct RunState {
  pipeline::Pipeline* p = nullptr;
  LidarSource* lidar = nullptr;  // lidar task
  InsSource* ins = nullptr;      // ins task
  // gps − mono: fixed for a replay (the data's clock is the replay's); live, written by the
  // INS task from its clock evidence. One word, relaxed: any recent value is a mapping.
  std::atomic<TimeNs> gps_minus_mono{0};
  [[nodiscard]] pipeline::MonoGpsMap clock() const noexcept {
    return pipeline::MonoGpsMap(gps_minus_mono.load(std::memory_order_relaxed));
  }
  int leap = pipeline::kDefaultLeapSeconds;
  TimeNs lag_ns = 0;
  bool virtual_clock = false;
  TaskSetParams tasks{};
  CountingPublisher publisher;      // cost task
  bool have_snapshot = false;       // cost task
  CanCostPublisher* can = nullptr;  // cost task (its line ring: the worker)
  bool live = false;                // live input: the clock is the INS mapping, not the data's
  GpioRoles* gpio = nullptr;        // monitor (inhibit, heartbeat), cost task (map-valid)
  ByteSink* can_log = nullptr;      // worker (virtual clock: the main loop)
  std::uint64_t can_log_failures = 0;
  std::vector<TimeNs> latencies;  // map task (capacity reserved at start-up)
  std::uint64_t latency_overflow = 0;
  std::atomic<bool> shutdown{false};  // main → cost task
  // INS task → cost task: the newest solution's INS status is outside the gate's good set
  // (the status frame then says InsBad, not just InsStale once the poses run out).
  std::atomic<bool> ins_status_bad{false};
  const sched::Executive* exec = nullptr;
  sched::TaskWatch watch;             // monitor
  TimeNs map_late_detection_ns = -1;  // monitor; read after the executive stopped
  std::uint64_t stall_job = 0;        // fault injection: this map job runs stall_ns long
  TimeNs stall_ns = 0;
  SdNotifier* notify = nullptr;         // systemd: READY/STOPPING from main, WATCHDOG from monitor
  WatchdogGate gate;                    // monitor; read after the executive stopped
  std::array<char, 192> notify_text{};  // monitor: the WATCHDOG/STATUS datagram, reused
};

// The data's time span on its GPS clock: first datum to the end of the replay (or the
// stop-after limit); live: unbounded.
struct DataSpan {
  TimeNs first_gps = 0;
  TimeNs end_gps = 0;
};

// The executive's deadline misses and budget overruns over every task so far (lock-free
// reads of the audit counters; bounded by the task table). Any task.
struct AuditTotals {
  std::uint64_t misses = 0;
  std::uint64_t overruns = 0;
};
inline AuditTotals audit_totals(const sched::Executive& exec) noexcept {
  AuditTotals t;
  for (const auto& a : exec.audits()) {
    t.misses += a.deadline_misses();
    t.overruns += a.budget_overruns();
  }
  return t;
}

}  // namespace terrastat::firmware
