#pragma once
// Sleeping until an absolute CLOCK_MONOTONIC time, cut short when a word changes: the
// executive's release sleep and the worker's idle sleep. A Linux futex (FUTEX_WAIT_BITSET,
// whose timeout is absolute on CLOCK_MONOTONIC, the same hrtimer clock_nanosleep with
// TIMER_ABSTIME uses), so that stop() can wake every sleeping thread at once instead of
// waiting up to a whole period for each to notice.
//
// No heap, no lock; a system call that blocks only until the deadline or a wake.
#include <atomic>
#include <cstdint>

#include "core/common/time.hpp"

namespace terrastat::sched {

enum class WaitResult : std::uint8_t {
  kDeadline,  // the deadline passed with the word unchanged
  kChanged,   // the word no longer holds `expected`
  kError,     // the futex call failed for another reason (counted by the caller)
};

// Returns once `deadline_ns` (CLOCK_MONOTONIC) has passed or `word` != `expected`,
// whichever is first. Bounded: each pass ends at the deadline, at a change or at a signal
// (signals are blocked in every thread that calls this), and a spurious wake-up is
// re-checked against both conditions.
WaitResult wait_until(const std::atomic<int>& word, int expected, TimeNs deadline_ns) noexcept;

// Wakes every thread in wait_until() on `word`. Call after changing it.
void wake_all(const std::atomic<int>& word) noexcept;

// CLOCK_MONOTONIC now, in nanoseconds.
TimeNs monotonic_now_ns() noexcept;

// The calling thread's CPU time so far (CLOCK_THREAD_CPUTIME_ID: user and system), in
// nanoseconds. A system call (no vDSO for this clock): per job, not per item.
TimeNs thread_cpu_now_ns() noexcept;

}  // namespace terrastat::sched
