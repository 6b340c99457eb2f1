#pragma once
// The release logic both executives share (threads on CLOCK_MONOTONIC and the virtual
// clock), so that what is counted as a miss, an overrun or a skipped release, and when the
// next job is released, cannot differ between a real run and its replay.
//
// Missed-release policy (as cyclictest): a task has at most one job at a time. When a job
// finishes after one or more of its later release times, those releases are skipped, each
// one counted, and the next job is released at the first release time that is not yet in
// the past. Releases stay on the original grid epoch + offset + k * period, so a late job
// never shifts the phase of the ones after it (no drift), and there is no catch-up burst.
#include <cstdint>

#include "core/common/time.hpp"
#include "sched/task.hpp"
#include "sched/task_audit.hpp"

namespace terrastat::sched {

// First release of a task after the executive's epoch.
constexpr TimeNs first_release(const TaskInfo& task, TimeNs epoch_ns) noexcept {
  return epoch_ns + task.offset_ns;
}

// Smallest release on the grid of `release_ns` that is >= now, and how many grid points
// strictly after `release_ns` and before that one were passed over.
struct NextRelease {
  TimeNs release_ns = 0;
  std::uint64_t skipped = 0;
};
constexpr NextRelease next_release(TimeNs release_ns, TimeNs period_ns, TimeNs now_ns) noexcept {
  const TimeNs next = release_ns + period_ns;
  if (next >= now_ns) {
    return {next, 0};
  }
  // k periods more so that next + k * period >= now (closed form, no loop).
  const TimeNs k = (now_ns - next + period_ns - 1) / period_ns;
  return {next + k * period_ns, static_cast<std::uint64_t>(k)};
}

// Records a finished job in the audit and returns the next release time.
inline TimeNs complete_job(const TaskInfo& task, TaskAudit& audit, const JobTimes& t) noexcept {
  audit.record(t, task.deadline_ns, task.budget_ns);
  const NextRelease n = next_release(t.release_ns, task.period_ns, t.end_ns);
  if (n.skipped != 0) {
    audit.add_skipped(n.skipped);
  }
  return n.release_ns;
}

static_assert(next_release(0, 10, 5).release_ns == 10);
static_assert(next_release(0, 10, 10).release_ns == 10);
static_assert(next_release(0, 10, 11).release_ns == 20 && next_release(0, 10, 11).skipped == 1);
static_assert(next_release(0, 10, 35).release_ns == 40 && next_release(0, 10, 35).skipped == 3);

}  // namespace terrastat::sched
