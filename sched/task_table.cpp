#include "sched/task_table.hpp"

#include <algorithm>
#include <cstring>

namespace terrastat::sched {
namespace {

SchedError validate(const TaskSpec& s, TimeNs deadline, TimeNs budget) noexcept {
  if (s.name.empty() || s.name.size() >= kTaskNameCapacity ||
      s.name.find('\0') != std::string_view::npos) {
    return SchedError::kBadName;
  }
  if (s.period_ns <= 0) {
    return SchedError::kBadPeriod;
  }
  if (deadline <= 0 || deadline > s.period_ns) {
    return SchedError::kBadDeadline;
  }
  if (budget <= 0 || budget > deadline) {
    return SchedError::kBadBudget;
  }
  if (s.offset_ns < 0 || s.offset_ns >= s.period_ns) {
    return SchedError::kBadOffset;
  }
  if (s.entry == nullptr) {
    return SchedError::kNoEntry;
  }
  if (s.cpu < -1 || s.cpu >= 1024) {  // CPU_SETSIZE
    return SchedError::kBadCpu;
  }
  if (s.task_class != TaskClass::kMonitor && s.task_class != TaskClass::kData &&
      s.task_class != TaskClass::kBackground) {
    return SchedError::kBadClass;
  }
  return SchedError::kOk;
}

}  // namespace

std::string_view to_string(TaskClass c) noexcept {
  switch (c) {
    case TaskClass::kMonitor:
      return "monitor";
    case TaskClass::kData:
      return "data";
    case TaskClass::kBackground:
      return "background";
  }
  return "unknown";
}

SchedError TaskTable::add(const TaskSpec& spec) noexcept {
  if (frozen_) {
    return SchedError::kTableFrozen;
  }
  if (count_ == kMaxTasks) {
    return SchedError::kTableFull;
  }
  const TimeNs deadline = spec.deadline_ns == 0 ? spec.period_ns : spec.deadline_ns;
  const TimeNs budget = spec.budget_ns == 0 ? deadline : spec.budget_ns;
  if (const SchedError e = validate(spec, deadline, budget); e != SchedError::kOk) {
    return e;
  }
  for (std::size_t i = 0; i < count_; ++i) {
    if (tasks_[i].name_view() == spec.name) {
      return SchedError::kBadName;
    }
  }
  TaskInfo& t = tasks_[count_];
  std::memcpy(t.name.data(), spec.name.data(), spec.name.size());
  t.name[spec.name.size()] = '\0';
  t.period_ns = spec.period_ns;
  t.deadline_ns = deadline;
  t.budget_ns = budget;
  t.offset_ns = spec.offset_ns;
  t.entry = spec.entry;
  t.context = spec.context;
  t.cost = spec.cost;
  t.cpu = spec.cpu;
  t.task_class = spec.task_class;
  ++count_;
  return SchedError::kOk;
}

SchedError TaskTable::freeze(int top_priority) noexcept {
  if (frozen_) {
    return SchedError::kTableFrozen;
  }
  if (count_ == 0) {
    return SchedError::kTableEmpty;
  }
  const auto realtime = static_cast<int>(
      std::count_if(tasks_.begin(), tasks_.begin() + static_cast<std::ptrdiff_t>(count_),
                    [](const TaskInfo& t) { return t.realtime(); }));
  if (top_priority > 99 || top_priority - realtime + 1 < 1) {
    return SchedError::kTooManyPriorities;
  }
  for (std::uint32_t i = 0; i < count_; ++i) {
    order_[i] = i;
  }
  // stable_sort keeps insertion order as the last tie-break.
  std::stable_sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(count_),
                   [this](std::uint32_t a, std::uint32_t b) {
                     const TaskInfo& x = tasks_[a];
                     const TaskInfo& y = tasks_[b];
                     if (x.task_class != y.task_class) {
                       return x.task_class < y.task_class;
                     }
                     if (x.deadline_ns != y.deadline_ns) {
                       return x.deadline_ns < y.deadline_ns;
                     }
                     return x.period_ns < y.period_ns;
                   });
  for (std::uint32_t r = 0; r < count_; ++r) {
    TaskInfo& t = tasks_[order_[r]];
    t.rank = r;
    // Ranks of real-time tasks come first, so r counts down from the top priority.
    t.priority = t.realtime() ? top_priority - static_cast<int>(r) : 0;
  }
  frozen_ = true;
  return SchedError::kOk;
}

}  // namespace terrastat::sched
