#pragma once
// Turns an audit log into the report's numbers: a per-task table of observed timing, the
// Liu-Layland utilisation test where it applies, the exact response-time analysis fed
// with the observed WCETs (rta.hpp), and a verdict with every reason it fails. Offline
// (allocates freely); not for the periodic path.
//
// What is analysed: the real-time tasks (monitor and data classes, SCHED_FIFO) in
// priority order, as one CPU. Background tasks (SCHED_OTHER) are listed but not
// analysed: fixed-priority analysis says nothing about the CFS scheduler.
//
// Release jitter in the analysis: a task's observed start delay includes the interference
// of higher-priority tasks, which the RTA already counts, so it is not used as J. Instead
// J for every task is the highest-priority task's observed maximum start delay: the
// wake-up latency of the OS itself (timer, scheduler), which nothing above it explains.
//
// Liu & Layland's bound is a theorem about rate-monotonic priorities, D = T, independent
// tasks without blocking and without release jitter. When any of these does not hold the
// test does not apply and the report says which condition failed, instead of printing
// "schedulable" from a bound that proves nothing for that set.
//
// The verdict passes only when: every real-time task is schedulable by the RTA; no task
// missed a deadline, overran its budget or had a clock anomaly; every task ran at least
// one job; the run was SCHED_FIFO with memory locked (header flags). An observed
// response above its RTA bound (the model did not hold) is a warning, not a failure:
// the deadlines themselves are checked by the miss count.
#include <cstdint>
#include <string>
#include <vector>

#include "sched/audit_log.hpp"
#include "sched/rta.hpp"

namespace terrastat::sched {

struct AuditTaskRow {
  std::string name;
  TimeNs period_ns = 0;
  TimeNs deadline_ns = 0;
  TimeNs budget_ns = 0;
  int priority = 0;
  TaskClass task_class = TaskClass::kData;
  bool analysed = false;  // a real-time task, in the RTA
  std::uint64_t jobs = 0;
  std::uint64_t misses = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped = 0;
  std::uint64_t anomalies = 0;
  TimeNs wcet_ns = 0;  // observed maximum execution time
  TimeNs exec_p50_ns = 0;
  TimeNs exec_p99_ns = 0;
  TimeNs exec_p999_ns = 0;
  TimeNs response_max_ns = 0;
  TimeNs jitter_p99_ns = 0;
  TimeNs jitter_max_ns = 0;
  double utilisation = 0.0;           // WCET / period (what the analysis assumes)
  double measured_utilisation = 0.0;  // total CPU time / elapsed time
  RtaTask rta_in;
  RtaResult rta;
  bool model_violated = false;  // observed response above the RTA bound
};

struct AuditAnalysis {
  std::vector<AuditTaskRow> rows;  // highest priority first (background tasks last)
  std::size_t analysed = 0;        // real-time rows, the first `analysed` of rows
  double utilisation = 0.0;        // of the analysed tasks
  double liu_layland_bound = 0.0;
  bool liu_layland_applies = false;
  std::string liu_layland_why_not;  // the first condition that fails, when it does not apply
  bool liu_layland_pass = false;    // meaningful only when it applies (sufficient test)
  bool rta_pass = false;
  // Tasks whose observed response exceeded the RTA bound: the model (one CPU, only these
  // tasks) did not hold during the run, e.g. other load on the machine.
  std::uint32_t model_violations = 0;
  std::uint32_t flags = 0;
  TimeNs elapsed_ns = 0;
  std::uint64_t misses = 0;
  std::uint64_t overruns = 0;
  std::uint64_t anomalies = 0;
  std::uint32_t never_ran = 0;
  std::vector<std::string> failures;  // every reason the verdict fails; empty: it passes
  std::vector<std::string> warnings;  // what the verdict does not fail on but a reader must see
  [[nodiscard]] bool pass() const noexcept { return failures.empty(); }
};

// `blocking_ns` applies to every analysed task but the lowest-priority one; it must be in
// [0, kMaxBlockingNs] (callers range-check user input; larger values are clamped).
inline constexpr TimeNs kMaxBlockingNs = TimeNs{3600} * kNsPerS;
AuditAnalysis analyse_audit(const AuditLog& log, TimeNs blocking_ns);

}  // namespace terrastat::sched
