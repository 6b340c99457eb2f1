#include "sched/task_audit.hpp"

namespace terrastat::sched {

void TaskAudit::record(const JobTimes& t, TimeNs deadline_ns, TimeNs budget_ns) noexcept {
  const TimeNs jitter = t.start_ns - t.release_ns;
  const TimeNs response = t.end_ns - t.release_ns;
  if (jitter < 0 || t.end_ns < t.start_ns || t.exec_ns < 0) {
    bump<std::uint64_t>(clock_anomalies_, 1);
  }
  if (jobs_.load(std::memory_order_relaxed) == 0) {
    first_release_.store(t.release_ns, std::memory_order_relaxed);
  }
  bump<std::uint64_t>(jobs_, 1);
  if (response > deadline_ns) {
    bump<std::uint64_t>(deadline_misses_, 1);
  }
  if (t.exec_ns > budget_ns) {
    bump<std::uint64_t>(budget_overruns_, 1);
  }
  raise(max_exec_, t.exec_ns);
  raise(max_response_, response);
  raise(max_jitter_, jitter);
  bump<TimeNs>(total_exec_, t.exec_ns);
  last_end_.store(t.end_ns, std::memory_order_relaxed);
  exec_.add(t.exec_ns);
  response_.add(response);
  jitter_.add(jitter);
}

void TaskAudit::snapshot(TaskAuditCounts& out) const noexcept {
  out.jobs = jobs_.load(std::memory_order_relaxed);
  out.deadline_misses = deadline_misses_.load(std::memory_order_relaxed);
  out.budget_overruns = budget_overruns_.load(std::memory_order_relaxed);
  out.skipped_releases = skipped_releases_.load(std::memory_order_relaxed);
  out.clock_anomalies = clock_anomalies_.load(std::memory_order_relaxed);
  out.max_exec_ns = max_exec_.load(std::memory_order_relaxed);
  out.max_response_ns = max_response_.load(std::memory_order_relaxed);
  out.max_jitter_ns = max_jitter_.load(std::memory_order_relaxed);
  out.total_exec_ns = total_exec_.load(std::memory_order_relaxed);
  out.first_release_ns = first_release_.load(std::memory_order_relaxed);
  out.last_end_ns = last_end_.load(std::memory_order_relaxed);
  exec_.snapshot(out.exec);
  response_.snapshot(out.response);
  jitter_.snapshot(out.jitter);
}

}  // namespace terrastat::sched
