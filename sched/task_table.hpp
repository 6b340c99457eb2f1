#pragma once
// The fixed task table: filled at initialisation, validated entry by entry, then frozen,
// which assigns priorities. After freeze() nothing in it changes, so both executives
// (threads and virtual clock) can read it without synchronisation.
//
// Priority order (rank 0 = highest):
//   1. class: monitor, then data, then background (task.hpp);
//   2. within a class, deadline-monotonic: shorter relative deadline first. Where D = T
//      this is rate-monotonic; where some D < T it is the optimal fixed-priority order
//      (Leung & Whitehead 1982), which rate-monotonic is not;
//   3. ties: shorter period, then the order tasks were added.
// So the same table always gives the same priorities and no two real-time tasks share one
// (SCHED_FIFO would otherwise run equal priorities in arrival order, which differs run to
// run). Monitor and data tasks get SCHED_FIFO priorities top_priority, top_priority - 1,
// ... in rank order; background tasks get priority 0 (SCHED_OTHER).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "sched/sched_error.hpp"
#include "sched/task.hpp"

namespace terrastat::sched {

class TaskTable {
 public:
  SchedError add(const TaskSpec& spec) noexcept;

  // Assigns ranks and priorities in the order above. Fails when the table is empty or the
  // real-time priorities would fall below 1.
  SchedError freeze(int top_priority = 80) noexcept;

  [[nodiscard]] bool frozen() const noexcept { return frozen_; }
  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  [[nodiscard]] const TaskInfo& operator[](std::size_t i) const noexcept { return tasks_[i]; }
  [[nodiscard]] std::span<const TaskInfo> tasks() const noexcept { return {tasks_.data(), count_}; }
  // Task indices from highest to lowest priority.
  [[nodiscard]] std::span<const std::uint32_t> by_priority() const noexcept {
    return {order_.data(), count_};
  }
  // Index of the task with the lowest priority.
  [[nodiscard]] std::uint32_t lowest() const noexcept { return order_[count_ - 1]; }

 private:
  std::array<TaskInfo, kMaxTasks> tasks_{};
  std::array<std::uint32_t, kMaxTasks> order_{};
  std::size_t count_ = 0;
  bool frozen_ = false;
};

}  // namespace terrastat::sched
