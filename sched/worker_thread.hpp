#pragma once
// A non-real-time worker thread for work that must stay off the real-time path: the
// global maps (fed by hand-over rings), checkpoint writes, fsync, other blocking I/O.
//
// What it guarantees, like the executive's threads: a stack preallocated and pre-faulted
// at start() (one mmap with a guard page), SCHED_OTHER (never competes with a SCHED_FIFO
// task for priority), an optional CPU (pick_non_rt_cpu() gives one away from the real-time
// CPU), every signal blocked from the thread's first instruction, the given name as its
// kernel thread name (first 15 bytes), and a bounded stop().
//
// Model: the entry function is the worker's whole life. It loops until stop_requested(),
// doing whatever work is pending (draining its rings) and then sleeping in wait_until()
// until the next notify(), a stop, or a deadline of its choosing (e.g. its next checkpoint).
//
// Thread roles:
//   start(), stop(), destructor: the owning thread (not the worker itself).
//   notify(): any thread, including a real-time task: wait-free, no heap, no lock; one
//     atomic increment, plus one FUTEX_WAKE system call only while the worker sleeps
//     (the call never blocks).
//   wait_until(), stop_requested(): the worker thread.
#include <pthread.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/common/time.hpp"
#include "sched/sched_error.hpp"

namespace terrastat::sched {

struct WorkerConfig {
  std::string_view name;                              // required; first 15 bytes kept
  int cpu = -1;                                       // -1: the kernel's choice
  std::size_t stack_bytes = std::size_t{256} * 1024;  // raised to the platform minimum
  TimeNs stop_timeout_ns = 200 * kNsPerMs;            // stop()'s bound
};

class WorkerThread;
using WorkerEntry = void (*)(void* context, WorkerThread& self) noexcept;

class WorkerThread {
 public:
  WorkerThread() noexcept = default;
  WorkerThread(const WorkerThread&) = delete;
  WorkerThread& operator=(const WorkerThread&) = delete;
  WorkerThread(WorkerThread&&) = delete;  // the thread holds its address
  WorkerThread& operator=(WorkerThread&&) = delete;
  // Stops (bounded) and then joins a thread stop() left behind: blocks until its entry
  // returns. A process that cannot wait exits instead, without destroying this object.
  ~WorkerThread();

  // Allocates the stack and starts the thread, which runs entry(context, *this) at once.
  // kBadName, kBadCpu, kStackAllocation, kThreadCreate, kAlreadyStarted.
  SchedError start(const WorkerConfig& config, WorkerEntry entry, void* context) noexcept;

  // Any thread: work is pending. Wait-free (see above).
  void notify() noexcept;

  // Worker: returns when notify() was called since the previous return, when stop() was
  // requested, or at `deadline_ns` (CLOCK_MONOTONIC), whichever is first. Returns
  // !stop_requested().
  bool wait_until(TimeNs deadline_ns) noexcept;
  [[nodiscard]] bool stop_requested() const noexcept {
    return stop_.load(std::memory_order_acquire);
  }

  // Owner: asks the worker to stop, wakes it, and waits at most stop_timeout_ns for its
  // entry to return. True when it did (the thread is joined); false when it did not: the
  // worker is reported on stderr and left behind (abandoned()), the caller not blocked.
  // Idempotent.
  bool stop() noexcept;

  [[nodiscard]] bool running() const noexcept { return created_ && !abandoned_; }
  [[nodiscard]] bool abandoned() const noexcept { return abandoned_; }
  // notify() calls, and the ones that had to wake the worker (a FUTEX_WAKE).
  [[nodiscard]] std::uint64_t notifications() const noexcept {
    return notifications_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t wakeups() const noexcept {
    return wakeups_.load(std::memory_order_relaxed);
  }
  // CPU time the worker thread used, creation to exit (CLOCK_THREAD_CPUTIME_ID, stored as it
  // exits, read with acquire); 0 until it has exited.
  [[nodiscard]] TimeNs thread_cpu_ns() const noexcept {
    return exited_.load(std::memory_order_acquire) ? cpu_ns_.load(std::memory_order_relaxed) : 0;
  }

 private:
  static void* trampoline(void* self) noexcept;
  SchedError allocate_stack(std::size_t bytes) noexcept;

  WorkerEntry entry_ = nullptr;
  void* context_ = nullptr;
  char name_[16] = {};
  pthread_t thread_{};
  bool created_ = false;
  bool abandoned_ = false;
  TimeNs stop_timeout_ns_ = 0;
  void* stack_ = nullptr;
  std::size_t stack_bytes_ = 0;
  std::atomic<int> seq_{0};  // bumped by notify() and stop(); the futex word
  std::atomic<bool> sleeping_{false};
  std::atomic<bool> stop_{false};
  std::atomic<TimeNs> cpu_ns_{0};  // stored before exited_
  std::atomic<bool> exited_{false};
  std::atomic<std::uint64_t> notifications_{0};
  std::atomic<std::uint64_t> wakeups_{0};
  int seen_ = 0;  // worker-private: seq_ at the last wait_until() return
};

}  // namespace terrastat::sched
