// The monitor's lateness rule on hand-made progress values: exact boundaries, one episode
// per incident, misses between passes, and the heartbeat verdict.
#include <catch2/catch.hpp>

#include <array>

#include "sched/task_table.hpp"
#include "sched/task_watch.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

namespace {

void nop(void*, const JobContext&) noexcept {}

}  // namespace

TEST_CASE("TaskWatch: late exactly when now > next_release + D", "[sched][watch]") {
  TaskTable table;
  REQUIRE(table.add({.name = "fast",
                     .period_ns = 10 * kNsPerMs,
                     .deadline_ns = 4 * kNsPerMs,
                     .entry = &nop}) == SchedError::kOk);
  REQUIRE(table.add({.name = "slow", .period_ns = 100 * kNsPerMs, .entry = &nop}) ==
          SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  TaskWatch w;
  std::array<TaskProgress, 2> p{};
  // Job of "fast" released at 1000 ms and running since 1000.5 ms; "slow" asleep until 1100.
  p[0] = {.next_release_ns = 1000 * kNsPerMs, .job_start_ns = 1000 * kNsPerMs + 500'000};
  p[1] = {.next_release_ns = 1100 * kNsPerMs};
  const TimeNs deadline = 1004 * kNsPerMs;
  REQUIRE(w.check(table.tasks(), p, deadline));  // at the deadline: not yet late
  REQUIRE_FALSE(w.late(0));
  REQUIRE_FALSE(w.check(table.tasks(), p, deadline + 1));  // 1 ns past it: late
  REQUIRE(w.late(0));
  REQUIRE_FALSE(w.late(1));
  REQUIRE(w.late_now() == 1);
  REQUIRE(w.late_release_ns(0) == 1000 * kNsPerMs);
  REQUIRE(w.detected_ns(0) == deadline + 1);
  // Still stuck at the next pass: one episode, two late passes.
  REQUIRE_FALSE(w.check(table.tasks(), p, deadline + 10 * kNsPerMs));
  REQUIRE(w.late_episodes(0) == 1);
  REQUIRE(w.late_passes(0) == 2);
  REQUIRE(w.detected_ns(0) == deadline + 1);  // the episode's first detection is kept
  // The job ends (a miss, recorded by the executive) and the task sleeps to 1020 ms.
  p[0] = {.next_release_ns = 1020 * kNsPerMs, .jobs = 1, .deadline_misses = 1};
  REQUIRE_FALSE(w.check(table.tasks(), p, 1015 * kNsPerMs));  // on time, but a new miss
  REQUIRE_FALSE(w.late(0));
  REQUIRE(w.misses_seen(0) == 1);
  REQUIRE(w.late_release_ns(0) == 0);
  REQUIRE(w.check(table.tasks(), p, 1016 * kNsPerMs));  // healthy again: no new miss
  // A second incident is a second episode.
  REQUIRE_FALSE(w.check(table.tasks(), p, 1024 * kNsPerMs + 1));
  REQUIRE(w.late_episodes(0) == 2);
  REQUIRE(w.passes() == 6);
  REQUIRE(w.unhealthy_passes() == 4);
}

TEST_CASE("TaskWatch: a job that never started is late too; before start nothing is",
          "[sched][watch]") {
  TaskTable table;
  REQUIRE(table.add({.name = "t", .period_ns = 10 * kNsPerMs, .entry = &nop}) == SchedError::kOk);
  REQUIRE(table.freeze() == SchedError::kOk);
  TaskWatch w;
  std::array<TaskProgress, 1> p{};
  REQUIRE(w.check(table.tasks(), p, 5'000 * kNsPerMs));  // next_release 0: not started yet
  p[0].next_release_ns = 100 * kNsPerMs;                 // released, starved, job_start 0
  REQUIRE_FALSE(w.check(table.tasks(), p, 111 * kNsPerMs));
  REQUIRE(w.late(0));
}
