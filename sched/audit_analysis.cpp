#include "sched/audit_analysis.hpp"

#include <algorithm>
#include <numeric>

namespace terrastat::sched {
namespace {

AuditTaskRow row_of(const AuditTaskRecord& t, const TaskAuditCounts& c) {
  AuditTaskRow r;
  r.name = t.name;
  r.period_ns = t.period_ns;
  r.deadline_ns = t.deadline_ns;
  r.budget_ns = t.budget_ns;
  r.priority = t.priority;
  r.jobs = c.jobs;
  r.misses = c.deadline_misses;
  r.overruns = c.budget_overruns;
  r.skipped = c.skipped_releases;
  r.anomalies = c.clock_anomalies;
  r.wcet_ns = c.max_exec_ns;
  // A bin's upper edge can pass the observed maximum; the maximum is a tighter bound.
  r.exec_p50_ns = std::min(c.exec.quantile(0.5), c.max_exec_ns);
  r.exec_p99_ns = std::min(c.exec.quantile(0.99), c.max_exec_ns);
  r.exec_p999_ns = std::min(c.exec.quantile(0.999), c.max_exec_ns);
  r.response_max_ns = c.max_response_ns;
  r.jitter_p99_ns = std::min(c.jitter.quantile(0.99), c.max_jitter_ns);
  r.jitter_max_ns = c.max_jitter_ns;
  r.utilisation = static_cast<double>(r.wcet_ns) / static_cast<double>(t.period_ns);
  const TimeNs span = c.last_end_ns - c.first_release_ns;
  r.measured_utilisation =
      span > 0 ? static_cast<double>(c.total_exec_ns) / static_cast<double>(span) : 0.0;
  return r;
}

}  // namespace

AuditAnalysis analyse_audit(const AuditLog& log, TimeNs blocking_ns) {
  AuditAnalysis a;
  a.flags = log.header.flags;
  std::vector<std::size_t> order(log.tasks.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t x, std::size_t y) { return log.tasks[x].rank < log.tasks[y].rank; });
  TimeNs first = 0;
  TimeNs last = 0;
  for (const std::size_t i : order) {
    a.rows.push_back(row_of(log.tasks[i], log.counts[i]));
    const TaskAuditCounts& c = log.counts[i];
    if (c.jobs != 0) {
      first = last == 0 ? c.first_release_ns : std::min(first, c.first_release_ns);
      last = std::max(last, c.last_end_ns);
    }
  }
  a.elapsed_ns = last - first;
  if (a.rows.empty()) {
    return a;
  }
  const TimeNs os_jitter = a.rows.front().jitter_max_ns;
  std::vector<RtaTask> in;
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    AuditTaskRow& r = a.rows[k];
    const bool lowest = k + 1 == a.rows.size();
    r.rta_in = {r.period_ns, r.deadline_ns, r.wcet_ns, lowest ? 0 : blocking_ns, os_jitter};
    in.push_back(r.rta_in);
  }
  std::vector<RtaResult> out(in.size());
  a.rta_pass = response_time_analysis(in, out);
  a.utilisation = utilisation(in);
  a.liu_layland_bound = liu_layland_bound(in.size());
  a.liu_layland_pass = a.utilisation <= a.liu_layland_bound;
  for (std::size_t k = 0; k < a.rows.size(); ++k) {
    a.rows[k].rta = out[k];
    if (out[k].schedulable && a.rows[k].response_max_ns > out[k].response_ns) {
      ++a.model_violations;
    }
  }
  return a;
}

}  // namespace terrastat::sched
