#include "sched/sched_error.hpp"

namespace terrastat::sched {

std::string_view to_string(SchedError e) noexcept {
  switch (e) {
    case SchedError::kOk:
      return "ok";
    case SchedError::kTableFull:
      return "task table full";
    case SchedError::kTableFrozen:
      return "task table already frozen";
    case SchedError::kTableEmpty:
      return "task table empty";
    case SchedError::kBadName:
      return "task name empty, too long or duplicated";
    case SchedError::kBadPeriod:
      return "period must be > 0";
    case SchedError::kBadDeadline:
      return "deadline must satisfy 0 < D <= period";
    case SchedError::kBadBudget:
      return "budget must satisfy 0 < budget <= deadline";
    case SchedError::kBadOffset:
      return "offset must satisfy 0 <= offset < period";
    case SchedError::kNoEntry:
      return "task has no entry function";
    case SchedError::kBadCpu:
      return "CPU index out of range";
    case SchedError::kBadClass:
      return "unknown task class";
    case SchedError::kTooManyPriorities:
      return "too many tasks for the priority range";
    case SchedError::kMemoryLockRefused:
      return "mlockall refused (pass allow_non_rt / --allow-non-rt to run without it)";
    case SchedError::kRealtimeRefused:
      return "SCHED_FIFO refused (pass allow_non_rt / --allow-non-rt to run without it)";
    case SchedError::kStackAllocation:
      return "could not allocate a thread stack";
    case SchedError::kThreadCreate:
      return "could not create a task thread";
    case SchedError::kAuditLog:
      return "could not open or write the audit log";
    case SchedError::kAlreadyStarted:
      return "executive already started";
  }
  return "unknown";
}

}  // namespace terrastat::sched
