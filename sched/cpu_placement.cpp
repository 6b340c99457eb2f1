#include "sched/cpu_placement.hpp"

namespace terrastat::sched {

int pick_non_rt_cpu(std::span<const TaskInfo> tasks, const cpu_set_t& allowed) noexcept {
  cpu_set_t rt;
  CPU_ZERO(&rt);
  bool any_pinned = false;
  for (const TaskInfo& t : tasks) {
    if (t.realtime() && t.cpu >= 0) {
      CPU_SET(static_cast<unsigned>(t.cpu), &rt);
      any_pinned = true;
    }
  }
  if (!any_pinned || CPU_COUNT(&allowed) < 2) {
    return -1;
  }
  for (int cpu = CPU_SETSIZE - 1; cpu >= 0; --cpu) {
    const auto c = static_cast<unsigned>(cpu);
    if (CPU_ISSET(c, &allowed) && !CPU_ISSET(c, &rt)) {
      return cpu;
    }
  }
  return -1;
}

int pick_non_rt_cpu(std::span<const TaskInfo> tasks) noexcept {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) {
    return -1;
  }
  return pick_non_rt_cpu(tasks, allowed);
}

}  // namespace terrastat::sched
