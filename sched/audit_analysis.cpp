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
  r.task_class = static_cast<TaskClass>(t.task_class);
  r.analysed = r.task_class != TaskClass::kBackground;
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

// The first of Liu & Layland's conditions the analysed set breaks, or empty.
std::string liu_layland_condition(const AuditAnalysis& a) {
  for (std::size_t k = 0; k < a.analysed; ++k) {
    const AuditTaskRow& r = a.rows[k];
    if (r.deadline_ns != r.period_ns) {
      return "task " + r.name + " has D < T";
    }
    if (r.rta_in.blocking_ns > 0) {
      return "blocking B > 0";
    }
    if (r.rta_in.jitter_ns > 0) {
      return "release jitter J > 0";
    }
    if (k > 0 && a.rows[k - 1].period_ns > r.period_ns) {
      return "priorities are not rate-monotonic (" + a.rows[k - 1].name + " above " + r.name + ")";
    }
  }
  return {};
}

void collect_failures(AuditAnalysis& a) {
  auto fail = [&](std::string s) { a.failures.push_back(std::move(s)); };
  for (const AuditTaskRow& r : a.rows) {
    if (r.jobs == 0) {
      fail("task " + r.name + " never ran");
    }
    if (r.analysed && !r.rta.schedulable) {
      fail("task " + r.name + " is not schedulable by the response-time analysis");
    }
  }
  if (a.misses != 0) {
    fail(std::to_string(a.misses) + " deadline misses observed");
  }
  if (a.overruns != 0) {
    fail(std::to_string(a.overruns) + " budget overruns observed");
  }
  if (a.anomalies != 0) {
    fail(std::to_string(a.anomalies) + " clock anomalies observed");
  }
  if (a.model_violations != 0) {
    // Not a failure by itself: every deadline was still met (or a miss fails above). The
    // bound uses CPU time as C, and wall-clock responses also hold interrupt handling and,
    // on a VM, the host's preemption, which a few-hundred-nanosecond excess shows.
    a.warnings.push_back(std::to_string(a.model_violations) +
                         " tasks responded slower than their RTA bound: the analysis' model "
                         "(one CPU, only these tasks, C = CPU time) did not hold, so its slack "
                         "figures are not proven for this run");
  }
  if ((a.flags & kAuditFlagNonRtScheduling) != 0) {
    fail("the run was not real-time (SCHED_FIFO refused)");
  }
  if ((a.flags & kAuditFlagMemoryNotLocked) != 0) {
    fail("memory was not locked during the run");
  }
}

}  // namespace

AuditAnalysis analyse_audit(const AuditLog& log, TimeNs blocking_ns) {
  blocking_ns = std::clamp<TimeNs>(blocking_ns, 0, kMaxBlockingNs);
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
    a.misses += c.deadline_misses;
    a.overruns += c.budget_overruns;
    a.anomalies += c.clock_anomalies;
    a.never_ran += c.jobs == 0 ? 1U : 0U;
    if (c.jobs != 0) {
      first = last == 0 ? c.first_release_ns : std::min(first, c.first_release_ns);
      last = std::max(last, c.last_end_ns);
    }
  }
  a.elapsed_ns = last - first;
  // Ranks put every real-time task before every background one (task_table.hpp).
  std::stable_partition(a.rows.begin(), a.rows.end(),
                        [](const AuditTaskRow& r) { return r.analysed; });
  a.analysed = static_cast<std::size_t>(std::count_if(
      a.rows.begin(), a.rows.end(), [](const AuditTaskRow& r) { return r.analysed; }));
  const TimeNs os_jitter = a.analysed > 0 ? a.rows.front().jitter_max_ns : 0;
  std::vector<RtaTask> in;
  for (std::size_t k = 0; k < a.analysed; ++k) {
    AuditTaskRow& r = a.rows[k];
    const bool lowest = k + 1 == a.analysed;
    r.rta_in = {r.period_ns, r.deadline_ns, r.wcet_ns, lowest ? 0 : blocking_ns, os_jitter};
    in.push_back(r.rta_in);
  }
  std::vector<RtaResult> out(in.size());
  a.rta_pass = response_time_analysis(in, out);
  a.utilisation = utilisation(in);
  a.liu_layland_bound = liu_layland_bound(in.size());
  a.liu_layland_why_not = liu_layland_condition(a);
  a.liu_layland_applies = a.liu_layland_why_not.empty();
  a.liu_layland_pass = a.liu_layland_applies && a.utilisation <= a.liu_layland_bound;
  for (std::size_t k = 0; k < a.analysed; ++k) {
    AuditTaskRow& r = a.rows[k];
    r.rta = out[k];
    r.model_violated = out[k].schedulable && r.response_max_ns > out[k].response_ns;
    a.model_violations += r.model_violated ? 1U : 0U;
  }
  collect_failures(a);
  return a;
}

}  // namespace terrastat::sched
