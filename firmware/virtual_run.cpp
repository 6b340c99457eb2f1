#include "firmware/virtual_run.hpp"

#include <cstdio>

#include "firmware/global_worker.hpp"
#include "firmware/run_report.hpp"
#include "firmware/task_entries.hpp"
#include "sched/executive.hpp"
#include "sched/task_table.hpp"
#include "sched/virtual_executive.hpp"

namespace terrastat::firmware {

// Single thread, simulated time; the global maps and the CAN log drained between slices.
void run_virtual(const RunOptions& o, RunState& run, const DataSpan& span, RunReport& rep) {
  sched::TaskTable table;
  if (const char* why = add_tasks(table, run)) {
    rep.error = why;
    return;
  }
  if (table.freeze(o.top_priority) != sched::SchedError::kOk) {
    rep.error = "task table refused";
    return;
  }
  // The simulated clock starts at 0 = the first datum, on a period boundary of every task.
  run.gps_minus_mono.store(span.first_gps);
  sched::VirtualExecutive vx(table, 0);
  std::fprintf(stderr, "terrastatd: init complete (virtual clock)\n");
  if (run.notify != nullptr) {
    // No monitor runs in real time here: readiness and stopping only, never pings.
    (void)run.notify->send("READY=1\nSTATUS=running (virtual clock; no watchdog pings)");
  }
  const std::uint64_t alloc0 = o.allocation_count != nullptr ? o.allocation_count() : 0;
  TimeNs last_progress = sched::Executive::now_ns();
  // Checkpoints on the simulated clock, so a virtual run writes the same ones every time.
  const TimeNs period = run.p->config().global.checkpoint_period_ns;
  TimeNs next_checkpoint = period;
  for (TimeNs t = 0; span.first_gps + t <= span.end_gps; t += 100 * kNsPerMs) {
    vx.run_until(t);
    while (run.p->global_step(pipeline::kCellRingCapacity) != 0) {
    }
    if (period > 0 && run.p->global().has_store() && t >= next_checkpoint) {
      (void)run.p->global_checkpoint();
      next_checkpoint += period;
    }
    (void)drain_can(run);
    if (o.stop_request != nullptr && o.stop_request->load()) {
      rep.stopped_by_signal = true;
      break;
    }
    if (o.progress && sched::Executive::now_ns() - last_progress > kNsPerS) {
      last_progress = sched::Executive::now_ns();
      progress_line(to_seconds(t), rep.data_seconds, run);
    }
  }
  if (run.notify != nullptr) {
    (void)run.notify->send("STOPPING=1\nSTATUS=stopping: final checkpoint and summary");
  }
  note_allocations(o, alloc0, rep);
  collect(vx, table, rep);
}

}  // namespace terrastat::firmware
