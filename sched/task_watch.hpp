#pragma once
// The monitor's view of every task: which ones are late right now. Called by a monitor
// task (TaskClass::kMonitor, above every data task) once per its period, so an overrun
// is seen within one monitor period of the deadline it passed, while the job is still
// running, not when it finally ends.
//
// The rule, for task i with relative deadline D_i, at the monitor's time `now`:
//   late  <=>  now > next_release_i + D_i
// next_release_i is the release of the job that is running or waiting to run (the
// executive only advances it when a job completes), so the one test covers a job that
// has run past its deadline (stuck) and a job that could not even start by its deadline
// (starved). A task that is asleep has next_release_i in the future and is never late.
//
// Per task and cause, counted: late passes (checks that found it late), late episodes
// (transitions on time -> late: one per incident, what a health report counts as "stuck"),
// and deadline misses the executive recorded since the previous pass. check() returns the
// heartbeat verdict: true only when no task is late and no new miss appeared.
//
// Thread role: check() from the monitor thread only (one writer); the accessors from any
// thread (relaxed atomics: each number is exact, together they are not one instant).
// No heap, no lock, no system call; O(tasks).
#include <array>
#include <atomic>
#include <cstdint>
#include <span>

#include "core/common/time.hpp"
#include "sched/executive.hpp"
#include "sched/task.hpp"

namespace terrastat::sched {

class TaskWatch {
 public:
  // One pass over the executive's tasks at CLOCK_MONOTONIC `now_ns`.
  bool check(const Executive& ex, TimeNs now_ns) noexcept;
  // The same rule from explicit inputs (tasks[i] with progress[i]); the pure form tests use.
  bool check(std::span<const TaskInfo> tasks, std::span<const TaskProgress> progress,
             TimeNs now_ns) noexcept;

  [[nodiscard]] bool late(std::size_t task) const noexcept { return load(state_[task].late) != 0; }
  [[nodiscard]] std::uint64_t late_passes(std::size_t task) const noexcept {
    return load(state_[task].late_passes);
  }
  [[nodiscard]] std::uint64_t late_episodes(std::size_t task) const noexcept {
    return load(state_[task].late_episodes);
  }
  // Deadline misses (completed late jobs) the passes have seen appear.
  [[nodiscard]] std::uint64_t misses_seen(std::size_t task) const noexcept {
    return load(state_[task].misses_seen);
  }
  // Release of the job found late at the start of the current episode, and the monitor
  // time that found it (0 when the task is on time).
  [[nodiscard]] TimeNs late_release_ns(std::size_t task) const noexcept {
    return static_cast<TimeNs>(load(state_[task].late_release));
  }
  [[nodiscard]] TimeNs detected_ns(std::size_t task) const noexcept {
    return static_cast<TimeNs>(load(state_[task].detected));
  }
  // Tasks late at the last pass; passes made; passes whose verdict was "not healthy".
  [[nodiscard]] std::uint32_t late_now() const noexcept {
    return static_cast<std::uint32_t>(load(late_now_));
  }
  [[nodiscard]] std::uint64_t passes() const noexcept { return load(passes_); }
  [[nodiscard]] std::uint64_t unhealthy_passes() const noexcept { return load(unhealthy_); }

 private:
  using Counter = std::atomic<std::uint64_t>;
  struct PerTask {
    Counter late{0};
    Counter late_passes{0};
    Counter late_episodes{0};
    Counter misses_seen{0};
    Counter last_misses{0};  // executive's miss count at the previous pass
    Counter late_release{0};
    Counter detected{0};
  };
  static std::uint64_t load(const Counter& c) noexcept { return c.load(std::memory_order_relaxed); }
  static void put(Counter& c, std::uint64_t v) noexcept { c.store(v, std::memory_order_relaxed); }
  bool observe(std::size_t task, const TaskInfo& info, const TaskProgress& p,
               TimeNs now_ns) noexcept;

  std::array<PerTask, kMaxTasks> state_{};
  Counter late_now_{0};
  Counter passes_{0};
  Counter unhealthy_{0};
};

}  // namespace terrastat::sched
