#include "firmware/threaded_run.hpp"

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "firmware/global_worker.hpp"
#include "firmware/host_clock.hpp"
#include "firmware/run_report.hpp"
#include "firmware/task_entries.hpp"
#include "sched/executive.hpp"
#include "sched/worker_thread.hpp"

namespace terrastat::firmware {
namespace {

using pipeline::MonoNs;

// Tasks added and the executive initialised (threads parked). False with rep.error set.
bool init_executive(const RunOptions& o, RunState& run, sched::Executive& exec, RunReport& rep) {
  if (const char* why = add_tasks(exec, run)) {
    rep.error = why;
    return false;
  }
  sched::ExecutiveConfig ec;
  ec.top_priority = o.top_priority;
  ec.stop_timeout_ns = o.stop_timeout_ns;
  ec.allow_non_rt = o.allow_non_rt;
  // One log per boot in the output folder (audit-NNNNNN.tslog, the previous ones kept).
  ec.audit_log_dir = o.audit_log_dir.empty() ? nullptr : o.audit_log_dir.c_str();
  if (exec.init(ec) != sched::SchedError::kOk) {
    rep.error = "executive init failed (real-time privileges refused? --allow-non-rt runs without)";
    return false;
  }
  rep.realtime = exec.rt_status().fifo && exec.rt_status().memory_locked;
  run.exec = &exec;
  return true;
}

// The main thread while the tasks run: progress, the end of the data, a stop request.
void wait_for_end(const RunOptions& o, const RunState& run, const DataSpan& span, RunReport& rep) {
  TimeNs last_progress = sched::Executive::now_ns();
  while (rep.error.empty()) {
    const timespec pause{0, 50'000'000};
    (void)nanosleep(&pause, nullptr);
    const TimeNs now_gps = run.clock().to_gps(MonoNs{sched::Executive::now_ns()}).ns;
    if (o.stop_request != nullptr && o.stop_request->load()) {
      rep.stopped_by_signal = true;
      return;
    }
    if (now_gps > span.end_gps) {
      return;
    }
    if (o.progress && sched::Executive::now_ns() - last_progress > kNsPerS) {
      last_progress = sched::Executive::now_ns();
      progress_line(to_seconds(now_gps - span.first_gps), rep.data_seconds, run);
    }
  }
}

// systemd: READY=1 once initialised, the watchdog gate armed so that the first ping is due
// one interval after the tasks start (epoch); STOPPING=1 when shutdown begins (after the
// shutdown flag, so the monitor sends nothing after it).
void notify_ready(const RunOptions& o, RunState& run, TimeNs epoch, bool realtime) {
  if (run.notify == nullptr) {
    return;
  }
  run.gate.start(run.notify->watchdog_interval_ns(), o.watchdog_max_misses, epoch, 0);
  (void)run.notify->send(realtime ? "READY=1\nSTATUS=running: SCHED_FIFO, memory locked"
                                  : "READY=1\nSTATUS=running: NOT real-time");
}

void notify_stopping(RunState& run) {
  if (run.notify != nullptr) {
    (void)run.notify->send("STOPPING=1\nSTATUS=stopping: output invalidated, final checkpoint");
  }
}

// The clock mapping at the start: a replay's first datum at the epoch; live, until the INS
// clock mapping exists, the host's CLOCK_REALTIME, taken as GPS-disciplined.
void set_start_clock(const RunOptions& o, RunState& run, const DataSpan& span, TimeNs epoch) {
  if (o.live) {
    run.gps_minus_mono.store(pipeline::gps_from_realtime(host_realtime_now(), run.leap).ns -
                             sched::Executive::now_ns());
  } else {
    run.gps_minus_mono.store(span.first_gps - epoch);
  }
}

// After the executive and the worker stopped: the monitor's and the audit's figures.
void collect_threaded(const sched::Executive& exec, const RunState& run, RunReport& rep) {
  for (std::size_t i = 0; i < exec.table().size(); ++i) {
    rep.stuck_reports += run.watch.late_episodes(i);
  }
  rep.abandoned_tasks = exec.abandoned_count();
  rep.map_late_detection_ns = run.map_late_detection_ns;
  rep.audit_log_file = exec.audit_log_file();
  rep.watchdog_pings = run.gate.pings();
  rep.watchdog_withheld = run.gate.withheld();
  collect(exec, exec.table(), rep);
  for (std::size_t i = 0; i < rep.tasks.size(); ++i) {
    rep.tasks[i].thread_cpu_ns = exec.thread_cpu_ns(i);
  }
}

}  // namespace

void run_threaded(const RunOptions& o, RunState& run, const DataSpan& span, RunReport& rep) {
  auto exec = std::make_unique<sched::Executive>();
  if (!init_executive(o, run, *exec, rep)) {
    return;
  }
  sched::WorkerThread worker;
  if (!start_worker(o, *exec, run, worker, rep)) {
    return;
  }
  // Start on a boundary of the longest period, far enough ahead for the threads to park.
  TimeNs longest = 0;
  for (const auto& t : o.tasks) {
    longest = std::max(longest, t.period_ns);
  }
  const TimeNs epoch = ((sched::Executive::now_ns() + 50 * kNsPerMs) / longest + 1) * longest;
  set_start_clock(o, run, span, epoch);
  std::fprintf(stderr, "terrastatd: init complete (threaded, %s)\n",
               rep.realtime ? "SCHED_FIFO, memory locked" : "NOT real-time");
  notify_ready(o, run, epoch, rep.realtime);
  const std::uint64_t alloc0 = o.allocation_count != nullptr ? o.allocation_count() : 0;
  if (exec->start(epoch) != sched::SchedError::kOk) {
    rep.error = "executive start failed";
  }
  wait_for_end(o, run, span, rep);
  // Output invalid first, then the tasks stop; the monitor's pings end with it.
  run.shutdown.store(true, std::memory_order_release);
  notify_stopping(run);
  const timespec grace{0, 120'000'000};  // one cost-task period and some
  (void)nanosleep(&grace, nullptr);
  note_allocations(o, alloc0, rep);
  const TimeNs stop0 = sched::Executive::now_ns();
  exec->stop();
  rep.stop_ns = sched::Executive::now_ns() - stop0;
  if (!worker.stop() && rep.error.empty()) {
    rep.error = "the global-map worker did not stop";
  }
  rep.worker_cpu_ns = worker.thread_cpu_ns();
  collect_threaded(*exec, run, rep);
}

}  // namespace terrastat::firmware
