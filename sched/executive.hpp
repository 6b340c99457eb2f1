#pragma once
// The threaded rate-monotonic executive: one SCHED_FIFO thread per task, created at
// init() with a preallocated, pre-faulted stack and optional CPU affinity, memory locked,
// releases at absolute CLOCK_MONOTONIC times (clock_nanosleep TIMER_ABSTIME), and the
// shared release logic (release_logic.hpp) deciding misses, overruns and skips.
//
// Life cycle: add() tasks, init() (allocates everything, creates the parked threads),
// start(), ..., stop(). After init() nothing allocates; the periodic path has no lock,
// no exception and no blocking call other than the release sleep itself.
//
// Real-time privileges: if mlockall or SCHED_FIFO is refused, init() fails with
// kMemoryLockRefused / kRealtimeRefused, unless allow_non_rt is set, in which case it
// prints a warning to stderr, runs the threads at SCHED_OTHER and records the
// degradation in rt_status() and in the audit log's header flags. It never degrades
// silently.
#include <pthread.h>

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/common/time.hpp"
#include "sched/audit_log.hpp"
#include "sched/os_hooks.hpp"
#include "sched/sched_error.hpp"
#include "sched/task_audit.hpp"
#include "sched/task_table.hpp"

namespace terrastat::sched {

struct ExecutiveConfig {
  int top_priority = 80;      // SCHED_FIFO priority of the shortest-period task
  bool allow_non_rt = false;  // run (loudly) without SCHED_FIFO / mlockall
  std::size_t stack_bytes = std::size_t{256} * 1024;
  // Held in /dev/cpu_dma_latency (PM QoS) while the executive exists, so idle CPUs stay
  // out of deep C-states whose exit latency lands on every release. -1: leave it alone.
  int cpu_dma_latency_us = 0;
  const char* audit_log_path = nullptr;  // null: no audit log task
  TimeNs audit_period_ns = kNsPerS;      // raised to the longest period if shorter
  OsHooks hooks = real_os_hooks();
};

struct RtStatus {
  bool memory_locked = false;
  bool fifo = false;
  int memory_lock_errno = 0;
  int fifo_errno = 0;
  bool dma_latency_held = false;  // cpu_dma_latency request in force
  int dma_latency_errno = 0;
};

class Executive {
 public:
  Executive() noexcept = default;
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;
  Executive(Executive&&) = delete;  // threads hold its address
  Executive& operator=(Executive&&) = delete;
  ~Executive();

  SchedError add(const TaskSpec& spec) noexcept { return table_.add(spec); }
  SchedError init(const ExecutiveConfig& config) noexcept;
  // Releases every task at epoch + offset (epoch 0: now + 20 ms, time for the threads to
  // reach their first sleep).
  SchedError start(TimeNs epoch_ns = 0) noexcept;
  // Stops at the end of the current jobs (waits at most the longest period), joins the
  // threads and writes the final audit snapshot. Idempotent.
  void stop() noexcept;

  static TimeNs now_ns() noexcept;  // CLOCK_MONOTONIC

  [[nodiscard]] const TaskTable& table() const noexcept { return table_; }
  [[nodiscard]] const TaskAudit& audit(std::size_t task) const noexcept { return audits_[task]; }
  [[nodiscard]] std::span<const TaskAudit> audits() const noexcept {
    return {audits_.data(), table_.size()};
  }
  [[nodiscard]] const RtStatus& rt_status() const noexcept { return rt_; }
  [[nodiscard]] TimeNs epoch_ns() const noexcept { return epoch_; }
  // clock_nanosleep failures other than EINTR, per task (should stay 0).
  [[nodiscard]] std::uint64_t sleep_errors(std::size_t task) const noexcept {
    return sleep_errors_[task].load(std::memory_order_relaxed);
  }
  [[nodiscard]] const AuditLogWriter& audit_log() const noexcept { return log_; }
  // The release the task will run next (any thread; relaxed). Every grid point before it
  // was either run as a job or counted as skipped: (next - first) / T == jobs + skipped.
  [[nodiscard]] TimeNs next_release(std::size_t task) const noexcept {
    return next_release_[task].load(std::memory_order_relaxed);
  }

 private:
  struct Worker {
    Executive* self = nullptr;
    std::uint32_t task = 0;
    pthread_t thread{};
    bool created = false;
  };
  enum State : int { kIdle, kParked, kRunning, kStopping };

  static void* thread_main(void* arg) noexcept;
  static void log_entry(void* context, const JobContext& job) noexcept;
  void run_task(std::uint32_t task) noexcept;
  void sleep_until(std::uint32_t task, TimeNs t) noexcept;
  SchedError add_log_task(const ExecutiveConfig& config) noexcept;
  SchedError lock_memory(const ExecutiveConfig& config) noexcept;
  void hold_dma_latency(int us) noexcept;
  SchedError allocate_stacks(std::size_t stack_bytes) noexcept;
  SchedError create_thread(std::uint32_t task, const ExecutiveConfig& config) noexcept;
  void join_all() noexcept;
  bool wait_parked() noexcept;
  [[nodiscard]] std::uint32_t audit_flags() const noexcept;

  TaskTable table_;
  std::array<TaskAudit, kMaxTasks> audits_{};
  std::array<Worker, kMaxTasks> workers_{};
  std::array<std::atomic<std::uint64_t>, kMaxTasks> sleep_errors_{};
  std::array<std::atomic<TimeNs>, kMaxTasks> next_release_{};
  std::atomic<int> state_{kIdle};
  std::atomic<std::uint32_t> parked_{0};  // threads that reached the start gate
  TimeNs epoch_ = 0;
  RtStatus rt_;
  bool fifo_refused_ = false;
  int dma_latency_fd_ = -1;
  void* stacks_ = nullptr;
  std::size_t stacks_bytes_ = 0;
  std::size_t stride_ = 0;
  AuditLogWriter log_;
  bool log_enabled_ = false;
};

}  // namespace terrastat::sched
