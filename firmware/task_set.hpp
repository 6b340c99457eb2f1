#pragma once
// The firmware's task set as the executive sees it: the configured tasks
// (config/firmware_config.hpp, in TaskId order) in nanoseconds. Priorities come from the
// executive: rate-monotonic from the periods, ties by the shorter deadline and then by the
// order of adding, so the monitor (shortest period, added first) sits above the data tasks.
#include <array>
#include <cmath>
#include <cstddef>
#include <string_view>

#include "config/firmware_config.hpp"
#include "core/common/time.hpp"

namespace terrastat::firmware {

enum class TaskId : std::size_t { kMonitor, kLidar, kIns, kMap, kCost, kCount };
static_assert(static_cast<std::size_t>(TaskId::kCount) == config::kTaskCount);
static_assert(static_cast<std::size_t>(TaskId::kMap) == config::kMapTaskIndex);
static_assert(static_cast<std::size_t>(TaskId::kMonitor) == config::kMonitorTaskIndex);

struct TaskParams {
  std::string_view name;
  TimeNs period_ns = 0;
  TimeNs deadline_ns = 0;  // relative; 0: = period
  TimeNs budget_ns = 0;    // 0: = deadline
  int cpu = -1;
  TimeNs modelled_cost_ns = 0;  // virtual clock: the job's modelled execution time
};

using TaskSetParams = std::array<TaskParams, config::kTaskCount>;

inline TaskSetParams task_params(const config::TaskSetConfig& c) {
  TaskSetParams out{};
  const auto ns = [](double s) { return static_cast<TimeNs>(std::llround(s * 1e9)); };
  for (std::size_t i = 0; i < c.size(); ++i) {
    out[i] = TaskParams{c[i].name,         ns(c[i].period_s), ns(c[i].deadline_s),
                        ns(c[i].budget_s), c[i].cpu,          ns(c[i].modelled_cost_s)};
  }
  return out;
}

}  // namespace terrastat::firmware
