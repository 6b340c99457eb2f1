#include "sched/os_wait.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <climits>

namespace terrastat::sched {
namespace {

// The futex word is the atomic's own int: libstdc++'s std::atomic<int>::wait uses it the
// same way. These pin the layout that makes it so.
static_assert(sizeof(std::atomic<int>) == sizeof(int));
static_assert(std::atomic<int>::is_always_lock_free);

// The kernel only compares and queues on the address (FUTEX_WAIT/WAKE never write it), so
// a pointer to const is what syscall() passes on.
const int* futex_word(const std::atomic<int>& word) noexcept {
  return reinterpret_cast<const int*>(&word);
}

}  // namespace

namespace {

TimeNs read_clock(clockid_t id) noexcept {
  timespec ts{};
  (void)clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

}  // namespace

TimeNs monotonic_now_ns() noexcept { return read_clock(CLOCK_MONOTONIC); }

TimeNs thread_cpu_now_ns() noexcept { return read_clock(CLOCK_THREAD_CPUTIME_ID); }

WaitResult wait_until(const std::atomic<int>& word, int expected, TimeNs deadline_ns) noexcept {
  const timespec ts{static_cast<time_t>(deadline_ns / kNsPerS),
                    static_cast<long>(deadline_ns % kNsPerS)};
  // Each pass ends at the deadline, a change, a wake or a signal; a wake without a change
  // (another waiter's) is rare, and the bound keeps a pathological storm finite.
  for (int pass = 0; pass < 1'000'000; ++pass) {
    if (word.load(std::memory_order_acquire) != expected) {
      return WaitResult::kChanged;
    }
    // No FUTEX_CLOCK_REALTIME flag: the absolute timeout is on CLOCK_MONOTONIC.
    const long rc = ::syscall(SYS_futex, futex_word(word), FUTEX_WAIT_BITSET_PRIVATE, expected, &ts,
                              nullptr, FUTEX_BITSET_MATCH_ANY);
    if (rc == 0 || errno == EAGAIN || errno == EINTR) {
      continue;  // woken, changed before we slept, or a signal: re-check both conditions
    }
    if (errno == ETIMEDOUT) {
      return word.load(std::memory_order_acquire) != expected ? WaitResult::kChanged
                                                              : WaitResult::kDeadline;
    }
    return WaitResult::kError;
  }
  return WaitResult::kError;
}

void wake_all(const std::atomic<int>& word) noexcept {
  ::syscall(SYS_futex, futex_word(word), FUTEX_WAKE_PRIVATE, INT_MAX, nullptr, nullptr, 0);
}

}  // namespace terrastat::sched
