#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <string>

#include "sched/task_table.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;

namespace {

void nop(void*, const JobContext&) noexcept {}

TaskSpec spec(const char* name, terrastat::TimeNs period_ms) {
  TaskSpec s;
  s.name = name;
  s.period_ns = period_ms * kNsPerMs;
  s.entry = &nop;
  return s;
}

}  // namespace

TEST_CASE("Task table rejects each kind of bad entry with its own error", "[sched][table]") {
  TaskTable t;
  TaskSpec s = spec("a", 10);
  s.period_ns = 0;
  REQUIRE(t.add(s) == SchedError::kBadPeriod);
  s = spec("a", 10);
  s.deadline_ns = 11 * kNsPerMs;
  REQUIRE(t.add(s) == SchedError::kBadDeadline);
  s = spec("a", 10);
  s.deadline_ns = 5 * kNsPerMs;
  s.budget_ns = 6 * kNsPerMs;
  REQUIRE(t.add(s) == SchedError::kBadBudget);
  s = spec("a", 10);
  s.offset_ns = 10 * kNsPerMs;
  REQUIRE(t.add(s) == SchedError::kBadOffset);
  s = spec("a", 10);
  s.entry = nullptr;
  REQUIRE(t.add(s) == SchedError::kNoEntry);
  s = spec("", 10);
  REQUIRE(t.add(s) == SchedError::kBadName);
  const std::string long_name(kTaskNameCapacity, 'x');
  s.name = long_name;
  REQUIRE(t.add(s) == SchedError::kBadName);
  REQUIRE(t.add(spec("a", 10)) == SchedError::kOk);
  REQUIRE(t.add(spec("a", 20)) == SchedError::kBadName);  // duplicate
  REQUIRE(t.size() == 1);
  // Defaults: D = T, budget = D.
  REQUIRE(t[0].deadline_ns == 10 * kNsPerMs);
  REQUIRE(t[0].budget_ns == 10 * kNsPerMs);
}

TEST_CASE("Rate-monotonic where D = T, with deterministic tie-breaks", "[sched][table]") {
  TaskTable t;
  REQUIRE(t.add(spec("slow", 100)) == SchedError::kOk);
  REQUIRE(t.add(spec("fast", 5)) == SchedError::kOk);
  TaskSpec tight = spec("tight", 20);
  tight.deadline_ns = 15 * kNsPerMs;
  REQUIRE(t.add(spec("mid-a", 20)) == SchedError::kOk);
  REQUIRE(t.add(tight) == SchedError::kOk);              // same period, shorter deadline: first
  REQUIRE(t.add(spec("mid-b", 20)) == SchedError::kOk);  // full tie: insertion order
  // Equal deadlines, different periods: the shorter period wins the tie.
  TaskSpec d20 = spec("d20-t40", 40);
  d20.deadline_ns = 20 * kNsPerMs;
  REQUIRE(t.add(d20) == SchedError::kOk);
  REQUIRE(t.freeze(90) == SchedError::kOk);
  REQUIRE(t.add(spec("late", 1)) == SchedError::kTableFrozen);
  const char* expected[] = {"fast", "tight", "mid-a", "mid-b", "d20-t40", "slow"};
  for (std::uint32_t r = 0; r < 6; ++r) {
    const TaskInfo& info = t[t.by_priority()[r]];
    CAPTURE(r);
    REQUIRE(info.name_view() == expected[r]);
    REQUIRE(info.rank == r);
    REQUIRE(info.priority == 90 - static_cast<int>(r));
  }
  REQUIRE(t[t.lowest()].name_view() == "slow");
}

TEST_CASE("Task table refuses to freeze into an impossible priority range", "[sched][table]") {
  TaskTable empty;
  REQUIRE(empty.freeze() == SchedError::kTableEmpty);
  TaskTable t;
  REQUIRE(t.add(spec("a", 1)) == SchedError::kOk);
  REQUIRE(t.add(spec("b", 2)) == SchedError::kOk);
  REQUIRE(t.freeze(1) == SchedError::kTooManyPriorities);  // would need priority 0
  REQUIRE(t.freeze(2) == SchedError::kOk);
  TaskTable full;
  for (std::size_t k = 0; k < kMaxTasks; ++k) {
    std::array<char, 8> name{};  // the table copies names
    std::snprintf(name.data(), name.size(), "t%zu", k);
    REQUIRE(full.add(spec(name.data(), 10)) == SchedError::kOk);
  }
  REQUIRE(full.add(spec("one-more", 10)) == SchedError::kTableFull);
}

// Deadline-monotonic, not rate-monotonic, when D < T. The set (C, T, D) in ms:
//   a = (2, 5, 5), b = (2, 10, 3).
// Rate-monotonic would put a first: R_b = 2 + ceil(4/5) * 2 = 4 > D_b = 3, a miss.
// Deadline-monotonic puts b first: R_b = 2 <= 3 and R_a = 2 + ceil(4/10) * 2 = 4 <= 5.
// (The response times are checked on the virtual clock in virtual_executive_test.cpp.)
TEST_CASE("Priorities are deadline-monotonic within a class", "[sched][table]") {
  TaskTable t;
  REQUIRE(t.add(spec("a", 5)) == SchedError::kOk);
  TaskSpec b = spec("b", 10);
  b.deadline_ns = 3 * kNsPerMs;
  REQUIRE(t.add(b) == SchedError::kOk);
  REQUIRE(t.freeze(80) == SchedError::kOk);
  REQUIRE(t[1].priority == 80);  // b: shorter deadline, longer period
  REQUIRE(t[0].priority == 79);
  // Negative control: the rate-monotonic order (period first) is the other one.
  REQUIRE(t[0].period_ns < t[1].period_ns);
}

TEST_CASE("Monitor class above data tasks, background at SCHED_OTHER below", "[sched][table]") {
  TaskTable t;
  TaskSpec bg = spec("bg", 1);  // the shortest period of all: class still comes first
  bg.task_class = TaskClass::kBackground;
  REQUIRE(t.add(bg) == SchedError::kOk);
  REQUIRE(t.add(spec("lidar", 1)) == SchedError::kOk);
  TaskSpec mon = spec("monitor", 50);
  mon.task_class = TaskClass::kMonitor;
  REQUIRE(t.add(mon) == SchedError::kOk);
  REQUIRE(t.add(spec("map", 20)) == SchedError::kOk);
  TaskSpec bad = spec("bad", 10);
  bad.task_class = static_cast<TaskClass>(7);
  REQUIRE(t.add(bad) == SchedError::kBadClass);
  // Three real-time tasks fit below priority 3; the background one needs no priority.
  REQUIRE(t.freeze(3) == SchedError::kOk);
  const char* order[] = {"monitor", "lidar", "map", "bg"};
  const int prio[] = {3, 2, 1, 0};
  for (std::uint32_t r = 0; r < 4; ++r) {
    CAPTURE(r);
    const TaskInfo& info = t[t.by_priority()[r]];
    REQUIRE(info.name_view() == order[r]);
    REQUIRE(info.priority == prio[r]);
    REQUIRE(info.realtime() == (r < 3));
  }
  REQUIRE(t[t.lowest()].task_class == TaskClass::kBackground);
  REQUIRE(to_string(TaskClass::kMonitor) == "monitor");
}
