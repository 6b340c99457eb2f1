#pragma once
// Every way setting up the executive can fail, each with its own code so a caller (and a
// test) can tell them apart.
#include <string_view>

namespace terrastat::sched {

enum class SchedError {
  kOk = 0,
  kTableFull,
  kTableFrozen,
  kTableEmpty,
  kBadName,
  kBadPeriod,
  kBadDeadline,
  kBadBudget,
  kBadOffset,
  kNoEntry,
  kBadCpu,
  kBadClass,
  kTooManyPriorities,  // the table does not fit below the top priority
  kMemoryLockRefused,  // mlockall failed and allow_non_rt was not given
  kRealtimeRefused,    // SCHED_FIFO refused and allow_non_rt was not given
  kStackAllocation,
  kThreadCreate,
  kAuditLog,
  kAlreadyStarted,
};

std::string_view to_string(SchedError e) noexcept;

}  // namespace terrastat::sched
