#include "sched/task_watch.hpp"

namespace terrastat::sched {

// Returns true when the task is on time and has no new miss.
bool TaskWatch::observe(std::size_t task, const TaskInfo& info, const TaskProgress& p,
                        TimeNs now_ns) noexcept {
  PerTask& s = state_[task];
  const bool is_late = p.next_release_ns != 0 && now_ns > p.next_release_ns + info.deadline_ns;
  if (is_late) {
    put(s.late_passes, load(s.late_passes) + 1);
    if (load(s.late) == 0) {
      put(s.late_episodes, load(s.late_episodes) + 1);
      put(s.late_release, static_cast<std::uint64_t>(p.next_release_ns));
      put(s.detected, static_cast<std::uint64_t>(now_ns));
    }
  } else if (load(s.late) != 0) {
    put(s.late_release, 0);
    put(s.detected, 0);
  }
  put(s.late, is_late ? 1U : 0U);
  // Misses are cumulative in the executive; a smaller count (a new run) restarts the base.
  const std::uint64_t before = load(s.last_misses);
  const std::uint64_t fresh = p.deadline_misses > before ? p.deadline_misses - before : 0;
  put(s.misses_seen, load(s.misses_seen) + fresh);
  put(s.last_misses, p.deadline_misses);
  return !is_late && fresh == 0;
}

bool TaskWatch::check(std::span<const TaskInfo> tasks, std::span<const TaskProgress> progress,
                      TimeNs now_ns) noexcept {
  bool healthy = true;
  std::uint64_t late = 0;
  for (std::size_t i = 0; i < tasks.size() && i < progress.size() && i < kMaxTasks; ++i) {
    healthy = observe(i, tasks[i], progress[i], now_ns) && healthy;
    late += this->late(i) ? 1U : 0U;
  }
  put(late_now_, late);
  put(passes_, load(passes_) + 1);
  if (!healthy) {
    put(unhealthy_, load(unhealthy_) + 1);
  }
  return healthy;
}

bool TaskWatch::check(const Executive& ex, TimeNs now_ns) noexcept {
  std::array<TaskProgress, kMaxTasks> progress{};
  const std::size_t n = ex.table().size();
  for (std::size_t i = 0; i < n; ++i) {
    progress[i] = ex.progress(i);
  }
  return check(ex.table().tasks(), {progress.data(), n}, now_ns);
}

}  // namespace terrastat::sched
