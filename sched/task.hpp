#pragma once
// A periodic task as the executive sees it: what to run, how often, by when, and for how
// long it may run. The entry is a plain function pointer plus a context pointer so that
// calling it can never allocate (a std::function could).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/common/time.hpp"

namespace terrastat::sched {

inline constexpr std::size_t kMaxTasks = 16;
inline constexpr std::size_t kTaskNameCapacity = 32;  // bytes, including the terminator

// What a job is told about itself.
struct JobContext {
  std::uint32_t task = 0;  // index in the task table
  std::uint64_t job = 0;   // 0, 1, 2 ... per task (skipped releases get no number)
  TimeNs release_ns = 0;   // the absolute release time on the executive's clock
  TimeNs deadline_ns = 0;  // absolute deadline
};

// Must not throw (the periodic path has no exception handling) and must not block.
using TaskEntry = void (*)(void* context, const JobContext& job) noexcept;

// Modelled execution time of a job, for the virtual clock (deterministic replay).
using CostModel = TimeNs (*)(void* context, const JobContext& job) noexcept;

// Priority class. Classes are strictly ordered: every monitor task runs above every data
// task (so the task that watches the others, and toggles the heartbeat, is never starved
// by the ones it watches), and both run at SCHED_FIFO. Background tasks run at
// SCHED_OTHER below all of them (non-real-time periodic work: the audit log's file
// writes), and by default on a CPU no real-time task is pinned to, when there is one.
enum class TaskClass : std::uint8_t {
  kMonitor = 0,
  kData = 1,
  kBackground = 2,
};

std::string_view to_string(TaskClass c) noexcept;

// Fill with designated initialisers: {.name = "map", .period_ns = ..., .entry = ...}.
struct TaskSpec {
  // Copied; at most kTaskNameCapacity - 1 bytes. The thread gets its first 15 bytes as
  // its kernel name (pthread_setname_np; the kernel's limit), so keep them distinctive.
  std::string_view name;
  TimeNs period_ns = 0;    // > 0
  TimeNs deadline_ns = 0;  // relative, 0 < D <= period; 0 means D = period
  TimeNs budget_ns = 0;    // execution-time budget, 0 < C <= D; 0 means budget = deadline
  TimeNs offset_ns = 0;    // first release after the epoch, 0 <= offset < period
  TaskEntry entry = nullptr;
  void* context = nullptr;
  int cpu = -1;              // CPU to pin the thread to; -1 leaves it to the kernel
  CostModel cost = nullptr;  // virtual clock only; null: measure the entry's CPU time
  TaskClass task_class = TaskClass::kData;
};

// A validated task with its rank (0 = highest priority; see task_table.hpp for the order).
struct TaskInfo {
  std::array<char, kTaskNameCapacity> name{};
  TimeNs period_ns = 0;
  TimeNs deadline_ns = 0;
  TimeNs budget_ns = 0;
  TimeNs offset_ns = 0;
  TaskEntry entry = nullptr;
  void* context = nullptr;
  CostModel cost = nullptr;
  int cpu = -1;
  TaskClass task_class = TaskClass::kData;
  std::uint32_t rank = 0;
  int priority = 0;  // SCHED_FIFO priority (higher runs first); 0 for background tasks

  [[nodiscard]] std::string_view name_view() const noexcept { return {name.data()}; }
  [[nodiscard]] bool realtime() const noexcept { return task_class != TaskClass::kBackground; }
};

}  // namespace terrastat::sched
