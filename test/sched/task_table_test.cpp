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

TEST_CASE("Rate-monotonic priorities with deterministic tie-breaks", "[sched][table]") {
  TaskTable t;
  REQUIRE(t.add(spec("slow", 100)) == SchedError::kOk);
  REQUIRE(t.add(spec("fast", 5)) == SchedError::kOk);
  TaskSpec tight = spec("tight", 20);
  tight.deadline_ns = 15 * kNsPerMs;
  REQUIRE(t.add(spec("mid-a", 20)) == SchedError::kOk);
  REQUIRE(t.add(tight) == SchedError::kOk);              // same period, shorter deadline: first
  REQUIRE(t.add(spec("mid-b", 20)) == SchedError::kOk);  // full tie: insertion order
  REQUIRE(t.freeze(90) == SchedError::kOk);
  REQUIRE(t.add(spec("late", 1)) == SchedError::kTableFrozen);
  const char* expected[] = {"fast", "tight", "mid-a", "mid-b", "slow"};
  for (std::uint32_t r = 0; r < 5; ++r) {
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
