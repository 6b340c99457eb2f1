#pragma once
// The run's figures into RunReport (daemon_run.hpp), and the progress line on
// stderr while it runs. Everything here runs on the main thread outside the tasks' periodic
// paths: collect() and fill_results() after the executive stopped (they allocate: task
// names, the report's vectors), progress_line() and note_allocations() while the tasks run
// (no allocation; stderr may block, which the main thread may).
#include <cstddef>
#include <cstdint>
#include <string>

#include "firmware/daemon_run.hpp"
#include "firmware/run_state.hpp"
#include "sched/task_audit.hpp"
#include "sched/task_table.hpp"

namespace terrastat::firmware {

// Each task's figures from the executive's audit (sched::Executive or
// sched::VirtualExecutive over `table`), appended to rep.tasks in table order.
template <class Exec>
void collect(const Exec& exec, const sched::TaskTable& table, RunReport& rep) {
  for (std::size_t i = 0; i < table.size(); ++i) {
    sched::TaskAuditCounts c;
    exec.audit(i).snapshot(c);
    TaskFigures f;
    f.name = std::string(table[i].name_view());
    f.jobs = c.jobs;
    f.misses = c.deadline_misses;
    f.overruns = c.budget_overruns;
    f.skipped = c.skipped_releases;
    f.wcet_ns = c.max_exec_ns;
    f.p99_exec_ns = c.exec.quantile(0.99);
    f.period_ns = table[i].period_ns;
    f.priority = table[i].priority;
    rep.tasks.push_back(f);
  }
}

// The publisher's counts, the snapshot hash and count, and the latency percentiles
// (reorders run.latencies in place). After the pipeline finished.
void fill_results(RunState& run, RunReport& rep);

// The allocations counted since `at_init` (the counter read at "init complete"), if the
// counting allocator is linked (o.allocation_count).
void note_allocations(const RunOptions& o, std::uint64_t at_init, RunReport& rep);

// "\rterrastatd: D / T s of data, N scans, M snapshots" on stderr (the caller paces it).
void progress_line(double data_s, double total_s, const RunState& run);

}  // namespace terrastat::firmware
