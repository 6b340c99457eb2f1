#pragma once
// The executive on a simulated clock: one thread, no sleeping, the same task table and the
// same release logic (release_logic.hpp) as the threaded executive, for deterministic
// replay and for tests that must drive overruns and misses on purpose.
//
// Model: preemptive fixed-priority scheduling on one CPU. At every instant the
// highest-priority released job runs; a release of a higher-priority task preempts it.
// A job's entry is called once, when the job first gets the CPU (its effects happen at
// its start time); its execution time, from the task's CostModel or, without one, the
// CPU time the entry actually took, then occupies the simulated CPU. With modelled costs
// a run is a pure function of the task table and the inputs.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/common/time.hpp"
#include "sched/task_audit.hpp"
#include "sched/task_table.hpp"

namespace terrastat::sched {

class VirtualExecutive {
 public:
  // `table` must be frozen and must outlive this object.
  explicit VirtualExecutive(const TaskTable& table, TimeNs epoch_ns = 0) noexcept;

  // Simulates up to `end_ns` (absolute simulated time). Can be called repeatedly.
  void run_until(TimeNs end_ns) noexcept;

  [[nodiscard]] TimeNs now() const noexcept { return now_; }
  [[nodiscard]] const TaskAudit& audit(std::size_t task) const noexcept { return audits_[task]; }
  [[nodiscard]] std::span<const TaskAudit> audits() const noexcept {
    return {audits_.data(), table_.size()};
  }
  [[nodiscard]] const TaskTable& table() const noexcept { return table_; }
  // Scheduling decisions taken (job starts + preemptions), a cheap fingerprint of a run.
  [[nodiscard]] std::uint64_t context_switches() const noexcept { return switches_; }

 private:
  struct Job {
    TimeNs next_release = 0;  // when not active: the next release; when active: this one
    TimeNs start = 0;
    TimeNs remaining = 0;
    TimeNs exec = 0;
    std::uint64_t number = 0;
    bool active = false;
    bool started = false;
  };

  void release_due() noexcept;
  [[nodiscard]] int highest_ready() const noexcept;
  [[nodiscard]] TimeNs next_pending_release() const noexcept;
  void start_job(std::uint32_t task) noexcept;
  void finish_job(std::uint32_t task) noexcept;

  const TaskTable& table_;
  TimeNs now_;
  int running_ = -1;
  std::uint64_t switches_ = 0;
  std::array<Job, kMaxTasks> jobs_{};
  std::array<TaskAudit, kMaxTasks> audits_{};
};

}  // namespace terrastat::sched
