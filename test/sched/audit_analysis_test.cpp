#include <catch2/catch.hpp>

#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>

#include "sched/audit_analysis.hpp"
#include "sched/audit_log.hpp"
#include "sched/virtual_executive.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

namespace {

void nop(void*, const JobContext&) noexcept {}
TimeNs cost_of(void* ctx, const JobContext&) noexcept { return *static_cast<TimeNs*>(ctx); }

}  // namespace

// End to end through the log: the Burns & Wellings set (C,T) = (3,7), (3,12), (5,20) ms run
// on the virtual clock for a hyperperiod, logged, read back and analysed. The observed
// WCETs are the modelled 3, 3, 5 ms, the top task never waits (J = 0), so the analysis
// must give the hand-computed R = 3, 6, 20 ms (see rta_test.cpp), the Liu-Layland test
// must be inconclusive (U = 0.929 > 0.780), and the observed maxima (which reach R at the
// critical instant) must not exceed the bounds.
TEST_CASE("Audit analysis of a logged virtual run matches the hand-computed RTA",
          "[sched][audit][rta]") {
  TimeNs c3 = 3 * kNsPerMs;
  TimeNs c5 = 5 * kNsPerMs;
  TaskTable table;
  const TimeNs periods[] = {20, 7, 12};
  TimeNs* costs[] = {&c5, &c3, &c3};
  const char* names[] = {"c", "a", "b"};  // added out of priority order on purpose
  for (int i = 0; i < 3; ++i) {
    TaskSpec s;
    s.name = names[i];
    s.period_ns = periods[i] * kNsPerMs;
    s.entry = &nop;
    s.cost = &cost_of;
    s.context = costs[i];
    REQUIRE(table.add(s) == SchedError::kOk);
  }
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(420 * kNsPerMs);
  const auto path = std::filesystem::temp_directory_path() /
                    ("terrastat_analysis_" + std::to_string(::getpid()) + ".bin");
  AuditLogWriter w;
  REQUIRE(w.open(path.c_str(), table, kAuditFlagVirtualClock, 0));
  REQUIRE(w.write_snapshot(ex->audits(), ex->now()));
  w.close();
  AuditLog log;
  REQUIRE(read_audit_log(path.string(), log).empty());
  std::filesystem::remove(path);

  const AuditAnalysis a = analyse_audit(log, 0);
  REQUIRE(a.rows.size() == 3);
  const char* order[] = {"a", "b", "c"};
  const TimeNs response_ms[] = {3, 6, 20};
  for (std::size_t k = 0; k < 3; ++k) {
    CAPTURE(k);
    REQUIRE(a.rows[k].name == order[k]);
    REQUIRE(a.rows[k].rta_in.jitter_ns == 0);
    REQUIRE(a.rows[k].rta.response_ns == response_ms[k] * kNsPerMs);
    REQUIRE(a.rows[k].response_max_ns == response_ms[k] * kNsPerMs);
    REQUIRE(a.rows[k].misses == 0);
  }
  REQUIRE(a.rows[2].rta.slack_ns == 0);
  REQUIRE(a.rta_pass);
  REQUIRE_FALSE(a.liu_layland_pass);
  REQUIRE(a.utilisation == Approx(3.0 / 7 + 0.25 + 0.25));
  REQUIRE(a.model_violations == 0);

  // One unit of blocking on a and b leaves c's bound at 20 (the lowest is never blocked)
  // but raises b's from 6 to 7 ms: R_b = 3 + 1 + ceil(7/7) * 3.
  const AuditAnalysis blocked = analyse_audit(log, 1 * kNsPerMs);
  REQUIRE(blocked.rows[0].rta.response_ns == 4 * kNsPerMs);
  REQUIRE(blocked.rows[1].rta.response_ns == 7 * kNsPerMs);
  REQUIRE(blocked.rows[2].rta.response_ns == 20 * kNsPerMs);
}

namespace {

// A log built by hand: one record and one count block per task, given in rank order.
struct HandTask {
  const char* name = "";
  TimeNs period_ms = 0;
  TimeNs deadline_ms = 0;
  TimeNs wcet_us = 0;
  TaskClass task_class = TaskClass::kData;
  std::uint64_t jobs = 100;
  std::uint64_t overruns = 0;
  TimeNs jitter_us = 0;
};

AuditLog hand_log(std::initializer_list<HandTask> tasks) {
  AuditLog log;
  int rank = 0;
  for (const HandTask& t : tasks) {
    AuditTaskRecord r;
    std::snprintf(r.name, sizeof r.name, "%s", t.name);
    r.period_ns = t.period_ms * kNsPerMs;
    r.deadline_ns = t.deadline_ms * kNsPerMs;
    r.budget_ns = r.deadline_ns;
    r.rank = rank;
    r.priority = t.task_class == TaskClass::kBackground ? 0 : 80 - rank;
    r.task_class = static_cast<std::uint32_t>(t.task_class);
    ++rank;
    log.tasks.push_back(r);
    TaskAuditCounts c;
    c.jobs = t.jobs;
    c.budget_overruns = t.overruns;
    c.max_exec_ns = t.wcet_us * 1000;
    c.max_response_ns = t.wcet_us * 1000;
    c.max_jitter_ns = t.jitter_us * 1000;
    log.counts.push_back(c);
  }
  log.header.task_count = static_cast<std::uint32_t>(log.tasks.size());
  return log;
}

bool has(const AuditAnalysis& a, const std::string& what) {
  for (const std::string& f : a.failures) {
    if (f.find(what) != std::string::npos) {
      return true;
    }
  }
  return false;
}

}  // namespace

// Liu-Layland's theorem holds for RM priorities, D = T, no blocking, no jitter. The same
// low-utilisation set (U = 0.1 + 0.1 = 0.2, far under the n = 2 bound 0.828) is
// "schedulable" by the bound only when all four hold; each broken condition makes the test
// not apply, with its reason, whatever U is.
TEST_CASE("Liu-Layland applies only with D = T, no blocking, no jitter, RM order",
          "[sched][audit][rta]") {
  const AuditAnalysis ok = analyse_audit(hand_log({{"a", 10, 10, 1000}, {"b", 20, 20, 2000}}), 0);
  REQUIRE(ok.liu_layland_applies);
  REQUIRE(ok.liu_layland_pass);
  REQUIRE(ok.pass());  // negative control for the failures below

  const AuditAnalysis dlt = analyse_audit(hand_log({{"a", 10, 10, 1000}, {"b", 20, 15, 2000}}), 0);
  REQUIRE_FALSE(dlt.liu_layland_applies);
  REQUIRE_FALSE(dlt.liu_layland_pass);
  REQUIRE(dlt.liu_layland_why_not == "task b has D < T");
  REQUIRE(dlt.rta_pass);  // the exact analysis still decides: R_b = 3 ms <= 15

  const AuditAnalysis blocked =
      analyse_audit(hand_log({{"a", 10, 10, 1000}, {"b", 20, 20, 2000}}), TimeNs{500} * 1000);
  REQUIRE(blocked.liu_layland_why_not == "blocking B > 0");
  REQUIRE_FALSE(blocked.liu_layland_pass);

  const AuditAnalysis jitter = analyse_audit(
      hand_log({{"a", 10, 10, 1000, TaskClass::kData, 100, 0, 30}, {"b", 20, 20, 2000}}), 0);
  REQUIRE(jitter.liu_layland_why_not == "release jitter J > 0");

  // A monitor with a long period above a fast data task: not rate-monotonic order.
  const AuditAnalysis mon = analyse_audit(
      hand_log({{"monitor", 50, 50, 100, TaskClass::kMonitor}, {"lidar", 1, 1, 100}}), 0);
  REQUIRE(mon.liu_layland_why_not == "priorities are not rate-monotonic (monitor above lidar)");
}

TEST_CASE("The verdict fails on a task that never ran and on budget overruns", "[sched][audit]") {
  const AuditAnalysis never =
      analyse_audit(hand_log({{"a", 10, 10, 1000}, {"idle", 20, 20, 0, TaskClass::kData, 0}}), 0);
  REQUIRE(never.rta_pass);  // C = 0 costs nothing in the RTA: that is why it must fail here
  REQUIRE_FALSE(never.pass());
  REQUIRE(has(never, "task idle never ran"));
  REQUIRE(never.never_ran == 1);

  const AuditAnalysis over = analyse_audit(
      hand_log({{"a", 10, 10, 1000, TaskClass::kData, 1000, 100}, {"b", 20, 20, 2000}}), 0);
  REQUIRE(over.rta_pass);
  REQUIRE_FALSE(over.pass());
  REQUIRE(has(over, "100 budget overruns observed"));
}

TEST_CASE("Background tasks are listed, not analysed; degraded runs fail", "[sched][audit]") {
  AuditLog log = hand_log({{"a", 10, 10, 1000},
                           {"b", 20, 20, 2000},
                           {"audit-log", 1000, 1000, 900'000, TaskClass::kBackground}});
  // The background task's 0.9 s WCET would make "b" miss if it were analysed as the
  // lowest real-time task; it is not, so the set is schedulable.
  AuditAnalysis a = analyse_audit(log, 0);
  REQUIRE(a.analysed == 2);
  REQUIRE(a.rows.size() == 3);
  REQUIRE_FALSE(a.rows[2].analysed);
  REQUIRE(a.rta_pass);
  REQUIRE(a.pass());
  REQUIRE(a.utilisation == Approx(0.2));
  log.header.flags = kAuditFlagNonRtScheduling;
  a = analyse_audit(log, 0);
  REQUIRE(has(a, "not real-time"));
}

// --blocking-us 1e308 once wrapped to a small number and reported "schedulable"; the
// analysis clamps, and the RTA's sums are overflow-checked.
TEST_CASE("RTA: overflow is 'not schedulable', never a wrapped bound", "[sched][rta]") {
  const TimeNs huge = std::numeric_limits<TimeNs>::max() / 2;
  const std::array<RtaTask, 2> tasks{RtaTask{10, 10, 1, 0, 0}, RtaTask{huge, huge, huge, huge, 0}};
  std::array<RtaResult, 2> out{};
  REQUIRE_FALSE(response_time_analysis(tasks, out));
  REQUIRE(out[1].overflow);
  REQUIRE_FALSE(out[1].schedulable);
  REQUIRE(out[0].schedulable);  // control: the first task is fine
  const AuditAnalysis a = analyse_audit(hand_log({{"a", 10, 10, 1000}, {"b", 20, 20, 2000}}), huge);
  REQUIRE(a.rows[0].rta_in.blocking_ns == kMaxBlockingNs);
  REQUIRE_FALSE(a.rta_pass);
}

// An observed response above the RTA bound is a warning, not a failure: here "b" was seen
// at 3.5 ms while its bound is R_b = 2 + 1 = 3 ms (both under D = 20 ms).
TEST_CASE("A violated model is a warning with every deadline met", "[sched][audit]") {
  AuditLog log = hand_log({{"a", 10, 10, 1000}, {"b", 20, 20, 2000}});
  log.counts[1].max_response_ns = 3'500'000;
  const AuditAnalysis a = analyse_audit(log, 0);
  REQUIRE(a.rows[1].rta.response_ns == 3 * kNsPerMs);
  REQUIRE(a.rows[1].model_violated);
  REQUIRE(a.model_violations == 1);
  REQUIRE(a.pass());
  REQUIRE(a.warnings.size() == 1);
}
