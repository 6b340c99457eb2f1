#pragma once
// The threaded fixed-priority executive: one thread per task (SCHED_FIFO for monitor and
// data tasks at deadline-monotonic priorities, SCHED_OTHER for background tasks; see
// task_table.hpp), created at init() with a preallocated, pre-faulted stack, optional CPU
// affinity, every signal blocked and the task's name as the thread name; memory locked;
// releases at absolute CLOCK_MONOTONIC times; the shared release logic
// (release_logic.hpp) deciding misses, overruns and skips.
//
// Life cycle: add() tasks, init() (allocates everything, creates the parked threads),
// start(), ..., stop(). After init() nothing allocates; the periodic path has no lock,
// no exception and no blocking call other than the release sleep itself (a futex wait
// with an absolute CLOCK_MONOTONIC timeout, os_wait.hpp, so that stop() can cut it short).
//
// Signals: every executive thread blocks every signal (the mask is set before the thread
// exists, so none can slip in). The process handles SIGTERM/SIGINT/SIGHUP on one thread of
// its own, e.g. through a signalfd on the main thread; a signal sent to the process is
// then never delivered to a real-time thread.
//
// Monitoring while a job runs: progress(i) publishes each task's next release and the
// start of its running job, so a monitor task (TaskWatch, task_watch.hpp) sees a task
// that has run past its deadline, or has not been able to start, while it happens.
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
#include "sched/lockfree/cache_line.hpp"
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
  // Audit log (audit_log.hpp), written by a background task the executive adds. Per
  // boot: with audit_log_dir the log is DIR/audit-NNNNNN.tslog, NNNNNN one more than the
  // highest index already there, so the previous run's log is never touched. With
  // audit_log_path that exact file is created and init() fails if it already exists.
  // Neither given: no audit log task.
  const char* audit_log_dir = nullptr;
  const char* audit_log_path = nullptr;
  TimeNs audit_period_ns = kNsPerS;            // raised to the longest period if shorter
  TimeNs audit_sync_period_ns = 10 * kNsPerS;  // fdatasync of the log by its (non-RT) task
  // CPU for background tasks left at cpu = -1: kAutoCpu picks one no real-time task is
  // pinned to (cpu_placement.hpp), -1 leaves them to the kernel.
  static constexpr int kAutoCpu = -2;
  int background_cpu = kAutoCpu;
  // stop() returns within this long of being called (plus one audit snapshot write):
  // threads whose job has not ended by then are reported and left behind.
  TimeNs stop_timeout_ns = 200 * kNsPerMs;
  OsHooks hooks = real_os_hooks();
};

// What a task is doing, as seen from another thread (progress()).
struct TaskProgress {
  TimeNs next_release_ns = 0;  // release of the job running or waiting to run, else the next
  TimeNs job_start_ns = 0;     // start of the running job; 0 when none is running
  std::uint64_t jobs = 0;      // completed jobs
  std::uint64_t deadline_misses = 0;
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
  // Bounded: wakes every sleeping thread at once, waits for running jobs to end for at
  // most ExecutiveConfig::stop_timeout_ns, joins the threads that ended, and writes and
  // syncs the final audit snapshot: returns within stop_timeout_ns plus that one write. A
  // thread whose job has not ended by then (a stuck job) is reported on stderr with its
  // task name, counted in abandoned(), and left behind without blocking the caller; the
  // final snapshot is then still written unless the stuck thread is the audit log's own.
  // Idempotent. Any thread except an executive thread.
  //
  // A left-behind thread still uses this object: the destructor joins it, so it blocks
  // until the stuck job returns. A process that cannot wait for that exits instead
  // (exit/_exit end every thread) without destroying the Executive.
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
    return tasks_[task].sleep_errors.load(std::memory_order_relaxed);
  }
  [[nodiscard]] const AuditLogWriter& audit_log() const noexcept { return log_; }
  // The release the task will run next (any thread; relaxed). Every grid point before it
  // was either run as a job or counted as skipped: (next - first) / T == jobs + skipped.
  [[nodiscard]] TimeNs next_release(std::size_t task) const noexcept {
    return tasks_[task].next_release.load(std::memory_order_acquire);
  }
  // Wait-free, any thread, no heap: the task's next release, running job's start and
  // counters. Memory orders: the task thread stores next_release with release after
  // complete_job() has updated the audit, and this loads it with acquire first, so the
  // jobs and misses read after it include every job before that release (a monitor that
  // sees a task back on time also sees the miss it just had). job_start is stored relaxed
  // before the entry is called and cleared after next_release: it is diagnostic (running
  // vs. not yet started) and may belong to the job before next_release; the lateness rule
  // (task_watch.hpp) uses next_release alone.
  [[nodiscard]] TaskProgress progress(std::size_t task) const noexcept;
  // CPU time the task's thread used from its creation to its exit: every job, and the
  // executive's own work around them (release, audit, sleep calls), so that the run's cost
  // on the executive can be set against the stages' (CLOCK_THREAD_CPUTIME_ID, stored by the
  // thread as it exits, read with acquire). 0 until the thread has exited.
  [[nodiscard]] TimeNs thread_cpu_ns(std::size_t task) const noexcept {
    return tasks_[task].exited.load(std::memory_order_acquire)
               ? tasks_[task].thread_cpu_ns.load(std::memory_order_relaxed)
               : 0;
  }
  // Threads stop() left behind, per task and in all (stop() reported each on stderr).
  [[nodiscard]] bool abandoned(std::size_t task) const noexcept { return workers_[task].abandoned; }
  [[nodiscard]] std::uint32_t abandoned_count() const noexcept;
  // The audit log file this run writes (empty without one).
  [[nodiscard]] const char* audit_log_file() const noexcept { return log_path_.data(); }

 private:
  struct Worker {
    Executive* self = nullptr;
    std::uint32_t task = 0;
    pthread_t thread{};
    bool created = false;    // created and not yet joined
    bool abandoned = false;  // stop() gave up waiting for it
  };
  // Per-task state other threads read, one cache line each so a task's stores do not
  // contend with its neighbours'.
  struct alignas(kCacheLine) Published {
    std::atomic<TimeNs> next_release{0};
    std::atomic<TimeNs> job_start{0};
    std::atomic<std::uint64_t> sleep_errors{0};
    std::atomic<TimeNs> thread_cpu_ns{0};  // the thread's CPU time, stored before `exited`
    std::atomic<bool> exited{false};       // set by the thread as its last act (release)
  };
  enum State : int { kIdle, kParked, kRunning, kStopping };

  static void* thread_main(void* arg) noexcept;
  static void log_entry(void* context, const JobContext& job) noexcept;
  void run_task(std::uint32_t task) noexcept;
  bool sleep_until(std::uint32_t task, TimeNs t) noexcept;
  SchedError add_log_task(const ExecutiveConfig& config) noexcept;
  SchedError lock_memory(const ExecutiveConfig& config) noexcept;
  void hold_dma_latency(int us) noexcept;
  SchedError allocate_stacks(std::size_t stack_bytes) noexcept;
  SchedError create_thread(std::uint32_t task, const ExecutiveConfig& config) noexcept;
  void join_all(TimeNs give_up_ns) noexcept;
  void join_abandoned() noexcept;
  void write_final_snapshot() noexcept;
  SchedError open_log(const ExecutiveConfig& config) noexcept;
  bool wait_parked() noexcept;
  [[nodiscard]] std::uint32_t audit_flags() const noexcept;

  TaskTable table_;
  std::array<TaskAudit, kMaxTasks> audits_{};
  std::array<Worker, kMaxTasks> workers_{};
  std::array<Published, kMaxTasks> tasks_{};
  std::atomic<int> state_{kIdle};
  std::atomic<std::uint32_t> parked_{0};  // threads that reached the start gate
  TimeNs epoch_ = 0;
  RtStatus rt_;
  bool fifo_refused_ = false;
  int dma_latency_fd_ = -1;
  int background_cpu_ = -1;
  TimeNs stop_timeout_ns_ = 0;
  TimeNs audit_sync_period_ns_ = 0;
  TimeNs last_sync_ns_ = 0;  // audit-log task only
  std::uint32_t log_task_ = 0;
  std::array<char, 4096> log_path_{};
  void* stacks_ = nullptr;
  std::size_t stacks_bytes_ = 0;
  std::size_t stride_ = 0;
  AuditLogWriter log_;
  bool log_enabled_ = false;
};

}  // namespace terrastat::sched
