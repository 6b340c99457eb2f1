#pragma once
// terrastatd's five tasks bound to the executive: each task's entry (the bodies of the
// lidar, INS, map and cost tasks here; the monitor's in monitor_task.hpp), in TaskId order,
// with its period, deadline, budget and CPU from TaskSetParams and, on the virtual clock,
// its modelled cost. Every entry's context is the run's RunState (run_state.hpp).
//
// Thread role: each entry runs on its own task only (one job at a time). The entries never
// allocate, block or throw, and each is bounded per job (the sources' and the pipeline's
// own bounds). add_tasks() is start-up.
#include <cstddef>

#include "firmware/run_state.hpp"
#include "sched/task_table.hpp"

namespace terrastat::firmware {

// Task i's spec (i < TaskId::kCount), its context `run` (which must outlive the executive).
sched::TaskSpec task_spec(std::size_t i, RunState& run) noexcept;

// Every task of run.tasks into `table` (a sched::TaskTable or a sched::Executive). nullptr
// on success, else the reason (a task's timing refused).
template <class Table>
const char* add_tasks(Table& table, RunState& run) {
  for (std::size_t i = 0; i < run.tasks.size(); ++i) {
    if (table.add(task_spec(i, run)) != sched::SchedError::kOk) {
      return "a task's period, deadline or budget was refused (0 < budget <= deadline <= period)";
    }
  }
  return nullptr;
}

}  // namespace terrastat::firmware
