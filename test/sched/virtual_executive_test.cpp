#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "sched/rta.hpp"
#include "sched/virtual_executive.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

namespace {

// Records what each job was told and models its execution time from a per-job table.
struct Probe {
  std::vector<JobContext> jobs;
  std::vector<std::uint32_t>* order = nullptr;  // shared start order across tasks
  TimeNs cost_ns = 0;
  std::int64_t long_job = -1;  // this job number costs long_cost_ns instead
  TimeNs long_cost_ns = 0;
};

void record(void* ctx, const JobContext& job) noexcept {
  auto* p = static_cast<Probe*>(ctx);
  p->jobs.push_back(job);  // test-only: the probe may allocate, the executive does not
  if (p->order != nullptr) {
    p->order->push_back(job.task);
  }
}

TimeNs modelled(void* ctx, const JobContext& job) noexcept {
  const auto* p = static_cast<const Probe*>(ctx);
  return static_cast<std::int64_t>(job.job) == p->long_job ? p->long_cost_ns : p->cost_ns;
}

TaskSpec spec(const char* name, TimeNs period, TimeNs cost, Probe& probe) {
  probe.cost_ns = cost;
  TaskSpec s;
  s.name = name;
  s.period_ns = period;
  s.entry = &record;
  s.cost = &modelled;
  s.context = &probe;
  return s;
}

}  // namespace

// One task, T = D = 10 ms, budget 4 ms, 2 ms per job except job 3 which takes 25 ms.
// Releases 0, 10, 20, 30; job 3 runs 30..55: a deadline miss (response 25 > 10), a budget
// overrun (25 > 4), and the releases at 40 and 50 are skipped (counted: 2). The next job
// is released at 60, on the original grid, then 70, 80, 90. run_until(100) stops before
// the release at 100 runs.
TEST_CASE("Virtual clock: overrun -> miss counted -> skip to the next release",
          "[sched][virtual]") {
  Probe p;
  p.long_job = 3;
  p.long_cost_ns = 25 * kNsPerMs;
  TaskTable table;
  TaskSpec s = spec("ctl", 10 * kNsPerMs, 2 * kNsPerMs, p);
  s.budget_ns = 4 * kNsPerMs;
  REQUIRE(table.add(s) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(100 * kNsPerMs);
  const std::vector<TimeNs> want{0, 10, 20, 30, 60, 70, 80, 90};
  REQUIRE(p.jobs.size() == want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    CAPTURE(k);
    REQUIRE(p.jobs[k].release_ns == want[k] * kNsPerMs);
    REQUIRE(p.jobs[k].job == k);  // skipped releases get no job number
    REQUIRE(p.jobs[k].deadline_ns == (want[k] + 10) * kNsPerMs);
  }
  auto c = std::make_unique<TaskAuditCounts>();
  ex->audit(0).snapshot(*c);
  REQUIRE(c->jobs == 8);
  REQUIRE(c->deadline_misses == 1);
  REQUIRE(c->budget_overruns == 1);
  REQUIRE(c->skipped_releases == 2);
  REQUIRE(c->max_exec_ns == 25 * kNsPerMs);
  REQUIRE(c->max_response_ns == 25 * kNsPerMs);
  REQUIRE(c->max_jitter_ns == 0);
  REQUIRE(c->clock_anomalies == 0);
}

// At a common release, jobs start in priority order whatever order they were added in.
TEST_CASE("Virtual clock: simultaneous releases run highest priority first", "[sched][virtual]") {
  std::vector<std::uint32_t> order;
  std::array<Probe, 3> p{};
  for (auto& x : p) {
    x.order = &order;
  }
  TaskTable table;
  REQUIRE(table.add(spec("slow", 40 * kNsPerMs, 1 * kNsPerMs, p[0])) == SchedError::kOk);
  REQUIRE(table.add(spec("fast", 10 * kNsPerMs, 1 * kNsPerMs, p[1])) == SchedError::kOk);
  REQUIRE(table.add(spec("mid", 20 * kNsPerMs, 1 * kNsPerMs, p[2])) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(5 * kNsPerMs);
  REQUIRE(order == std::vector<std::uint32_t>{1, 2, 0});
  // The slow task waited for the two others: start jitter 2 ms, response 3 ms.
  auto c = std::make_unique<TaskAuditCounts>();
  ex->audit(0).snapshot(*c);
  REQUIRE(c->max_jitter_ns == 2 * kNsPerMs);
  REQUIRE(c->max_response_ns == 3 * kNsPerMs);
}

// Critical-instant theorem: with synchronous release and every job taking exactly its
// WCET, the first jobs see the worst case, so the simulated maximum response over a
// hyperperiod must equal the exact RTA value (an independent computation of the same
// quantity). Burns & Wellings set, in ms: (C,T) = (3,7), (3,12), (5,20): R = 3, 6, 20.
TEST_CASE("Virtual clock reproduces the RTA worst case at the critical instant",
          "[sched][virtual][rta]") {
  std::array<Probe, 3> p{};
  TaskTable table;
  REQUIRE(table.add(spec("a", 7 * kNsPerMs, 3 * kNsPerMs, p[0])) == SchedError::kOk);
  REQUIRE(table.add(spec("b", 12 * kNsPerMs, 3 * kNsPerMs, p[1])) == SchedError::kOk);
  REQUIRE(table.add(spec("c", 20 * kNsPerMs, 5 * kNsPerMs, p[2])) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(420 * kNsPerMs);  // hyperperiod lcm(7, 12, 20)
  const std::array<RtaTask, 3> set{RtaTask{7, 7, 3, 0, 0}, RtaTask{12, 12, 3, 0, 0},
                                   RtaTask{20, 20, 5, 0, 0}};
  std::array<RtaResult, 3> r{};
  REQUIRE(response_time_analysis(set, r));
  const std::array<std::uint64_t, 3> jobs{60, 35, 21};
  for (std::uint32_t i = 0; i < 3; ++i) {
    auto c = std::make_unique<TaskAuditCounts>();
    ex->audit(i).snapshot(*c);
    CAPTURE(i);
    REQUIRE(c->max_response_ns == r[i].response_ns * kNsPerMs);
    REQUIRE(c->deadline_misses == 0);
    REQUIRE(c->skipped_releases == 0);
    REQUIRE(c->jobs == jobs[i]);
  }
}

// (C,T) = (2,5), (4,7) ms: tau1 runs 0-2, tau2 2-5, tau1 preempts 5-7, tau2 finishes at 8,
// one past its deadline of 7: a miss, and its release at 7 passed while it ran, so it is
// skipped and tau2's next job is released at 14.
TEST_CASE("Virtual clock: the unschedulable pair misses where RTA says", "[sched][virtual]") {
  std::array<Probe, 2> p{};
  TaskTable table;
  REQUIRE(table.add(spec("t1", 5 * kNsPerMs, 2 * kNsPerMs, p[0])) == SchedError::kOk);
  REQUIRE(table.add(spec("t2", 7 * kNsPerMs, 4 * kNsPerMs, p[1])) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(9 * kNsPerMs);
  auto c = std::make_unique<TaskAuditCounts>();
  ex->audit(1).snapshot(*c);
  REQUIRE(c->jobs == 1);
  REQUIRE(c->max_response_ns == 8 * kNsPerMs);
  REQUIRE(c->deadline_misses == 1);
  REQUIRE(c->skipped_releases == 1);
  ex->run_until(15 * kNsPerMs);
  REQUIRE(p[1].jobs.size() == 2);
  REQUIRE(p[1].jobs[1].release_ns == 14 * kNsPerMs);
}

TEST_CASE("Virtual clock: without a cost model the entry's CPU time is measured",
          "[sched][virtual]") {
  struct Burn {
    static void run(void* ctx, const JobContext&) noexcept {
      auto* sink = static_cast<std::atomic<std::uint64_t>*>(ctx);  // not optimised away
      for (std::uint64_t i = 0; i < 200'000; ++i) {
        sink->fetch_add(i, std::memory_order_relaxed);
      }
    }
  };
  std::atomic<std::uint64_t> sink{0};
  TaskTable table;
  TaskSpec s;
  s.name = "burn";
  s.period_ns = 100 * kNsPerMs;
  s.entry = &Burn::run;
  s.context = &sink;
  REQUIRE(table.add(s) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(250 * kNsPerMs);
  auto c = std::make_unique<TaskAuditCounts>();
  ex->audit(0).snapshot(*c);
  REQUIRE(c->jobs == 3);
  REQUIRE(c->max_exec_ns > 0);
  REQUIRE(c->max_response_ns == c->max_exec_ns);  // nothing else ran
}

// Deadline-monotonic order schedules what rate-monotonic order cannot (task_table_test.cpp
// works the set): (C, T, D) = a (2, 5, 5), b (2, 10, 3) ms, both released at 0.
// b runs 0-2 (response 2 <= 3), a runs 2-4 (response 4 <= 5), then a alone at 5, 10, ...
// Over 100 ms no task misses; the worst responses are exactly 2 and 4 ms.
TEST_CASE("Virtual clock: deadline-monotonic priorities meet D < T", "[sched][virtual]") {
  std::array<Probe, 2> p{};
  TaskTable table;
  REQUIRE(table.add(spec("a", 5 * kNsPerMs, 2 * kNsPerMs, p[0])) == SchedError::kOk);
  TaskSpec b = spec("b", 10 * kNsPerMs, 2 * kNsPerMs, p[1]);
  b.deadline_ns = 3 * kNsPerMs;
  REQUIRE(table.add(b) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  auto ex = std::make_unique<VirtualExecutive>(table);
  ex->run_until(100 * kNsPerMs);
  auto ca = std::make_unique<TaskAuditCounts>();
  auto cb = std::make_unique<TaskAuditCounts>();
  ex->audit(0).snapshot(*ca);
  ex->audit(1).snapshot(*cb);
  REQUIRE(ca->deadline_misses == 0);
  REQUIRE(cb->deadline_misses == 0);
  REQUIRE(cb->max_response_ns == 2 * kNsPerMs);
  REQUIRE(ca->max_response_ns == 4 * kNsPerMs);
  REQUIRE(ca->jobs == 20);
  REQUIRE(cb->jobs == 10);
}
