#pragma once
// Turns an audit log into the report's numbers: a per-task table of observed timing, the
// Liu-Layland utilisation test and the exact response-time analysis fed with the observed
// WCETs (rta.hpp). Offline (allocates freely); not for the periodic path.
//
// Release jitter in the analysis: a task's observed start delay includes the interference
// of higher-priority tasks, which the RTA already counts, so it is not used as J. Instead
// J for every task is the highest-priority task's observed maximum start delay: the
// wake-up latency of the OS itself (timer, scheduler), which nothing above it explains.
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
};

struct AuditAnalysis {
  std::vector<AuditTaskRow> rows;  // highest priority first
  double utilisation = 0.0;
  double liu_layland_bound = 0.0;
  bool liu_layland_pass = false;  // sufficient only (and only meaningful with D = T)
  bool rta_pass = false;
  // Tasks whose observed response exceeded the RTA bound: the model (one CPU, only these
  // tasks) did not hold during the run, e.g. other load on the machine.
  std::uint32_t model_violations = 0;
  std::uint32_t flags = 0;
  TimeNs elapsed_ns = 0;
};

// `blocking_ns` applies to every task but the lowest-priority one.
AuditAnalysis analyse_audit(const AuditLog& log, TimeNs blocking_ns);

}  // namespace terrastat::sched
