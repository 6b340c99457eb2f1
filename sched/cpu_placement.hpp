#pragma once
// Where non-real-time threads go: a CPU that no real-time task is pinned to, so that the
// background tasks, the global-map worker and blocking I/O (fsync) never compete with the
// real-time CPU, on machines that have more than one.
//
// Initialisation only (reads the process's affinity mask with a system call).
#include <sched.h>

#include <span>

#include "sched/task.hpp"

namespace terrastat::sched {

// The highest-numbered CPU in `allowed` that no real-time (monitor or data) task in
// `tasks` is pinned to; -1 when there is none, when `allowed` holds a single CPU, or when
// no real-time task is pinned (then no CPU is "the real-time one" and the kernel places
// threads best).
int pick_non_rt_cpu(std::span<const TaskInfo> tasks, const cpu_set_t& allowed) noexcept;

// The same against this process's affinity mask (sched_getaffinity); -1 if it is unreadable.
int pick_non_rt_cpu(std::span<const TaskInfo> tasks) noexcept;

}  // namespace terrastat::sched
