#include "sched/executive.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "sched/cpu_placement.hpp"
#include "sched/os_wait.hpp"
#include "sched/release_logic.hpp"

namespace terrastat::sched {
namespace {

void warn_non_rt(const char* what, int err) noexcept {
  std::fprintf(stderr,
               "\n*** terrastat executive WARNING: %s refused (%s). Running WITHOUT real-time "
               "guarantees because allow_non_rt was given; the audit log records this. ***\n\n",
               what, std::strerror(err));
}

}  // namespace

TimeNs Executive::now_ns() noexcept { return monotonic_now_ns(); }

Executive::~Executive() {
  stop();
  join_abandoned();  // blocks until a stuck job returns: see stop() in the header
  log_.close();
  if (stacks_ != nullptr) {
    ::munmap(stacks_, stacks_bytes_);
  }
  if (dma_latency_fd_ >= 0) {
    ::close(dma_latency_fd_);  // closing the file withdraws the request
  }
}

// Not a privilege the executive insists on: without it releases are merely later on
// machines with deep idle states, so a refusal is reported, not fatal.
void Executive::hold_dma_latency(int us) noexcept {
  if (us < 0) {
    return;
  }
  const int fd = ::open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  const auto value = static_cast<std::int32_t>(us);
  if (fd < 0 || ::write(fd, &value, sizeof(value)) != static_cast<ssize_t>(sizeof(value))) {
    rt_.dma_latency_errno = errno;
    std::fprintf(stderr, "terrastat executive: note: /dev/cpu_dma_latency not held: %s\n",
                 std::strerror(errno));
    if (fd >= 0) {
      ::close(fd);
    }
    return;
  }
  dma_latency_fd_ = fd;
  rt_.dma_latency_held = true;
}

SchedError Executive::add_log_task(const ExecutiveConfig& config) noexcept {
  TimeNs longest = config.audit_period_ns;
  for (const TaskInfo& t : table_.tasks()) {
    longest = std::max(longest, t.period_ns);
  }
  // Background class: its pwrite and fdatasync may block on the disk, which no
  // real-time task may do; SCHED_OTHER keeps it below them all and off their CPU.
  log_task_ = static_cast<std::uint32_t>(table_.size());
  return table_.add({.name = "audit-log",
                     .period_ns = longest,
                     .entry = &Executive::log_entry,
                     .context = this,
                     .task_class = TaskClass::kBackground});
}

SchedError Executive::open_log(const ExecutiveConfig& config) noexcept {
  bool ok = false;
  if (config.audit_log_dir != nullptr) {
    ok = log_.open_next(config.audit_log_dir, table_, audit_flags(), 0);
  } else {
    ok = log_.open(config.audit_log_path, table_, audit_flags(), 0);
  }
  if (!ok) {
    std::fprintf(stderr, "terrastat executive: audit log %s: %s\n",
                 config.audit_log_dir != nullptr ? config.audit_log_dir : config.audit_log_path,
                 std::strerror(log_.last_errno()));
    return SchedError::kAuditLog;
  }
  std::snprintf(log_path_.data(), log_path_.size(), "%s", log_.path());
  return SchedError::kOk;
}

SchedError Executive::lock_memory(const ExecutiveConfig& config) noexcept {
  const int err = config.hooks.lock_memory();
  rt_.memory_locked = err == 0;
  rt_.memory_lock_errno = err;
  if (err == 0) {
    return SchedError::kOk;
  }
  if (!config.allow_non_rt) {
    std::fprintf(stderr, "terrastat executive: mlockall failed: %s\n", std::strerror(err));
    return SchedError::kMemoryLockRefused;
  }
  warn_non_rt("mlockall", err);
  return SchedError::kOk;
}

SchedError Executive::allocate_stacks(std::size_t stack_bytes) noexcept {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t usable = std::max(stack_bytes, min_stack_bytes());
  stride_ = (usable + page - 1) / page * page + page;  // + one guard page below each stack
  stacks_bytes_ = stride_ * table_.size();
  // MAP_POPULATE faults every page in now, so the first jobs do not page-fault even when
  // mlockall was refused.
  void* p = ::mmap(nullptr, stacks_bytes_, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_STACK | MAP_POPULATE, -1, 0);
  if (p == MAP_FAILED) {
    return SchedError::kStackAllocation;
  }
  stacks_ = p;
  for (std::size_t i = 0; i < table_.size(); ++i) {
    ::mprotect(static_cast<char*>(p) + i * stride_, page, PROT_NONE);
  }
  return SchedError::kOk;
}

SchedError Executive::create_thread(std::uint32_t task, const ExecutiveConfig& config) noexcept {
  const TaskInfo& info = table_[task];
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  void* stack = static_cast<char*>(stacks_) + task * stride_ + page;
  Worker& w = workers_[task];
  w.self = this;
  w.task = task;
  const int cpu = info.cpu >= 0 || info.realtime() ? info.cpu : background_cpu_;
  // The new thread inherits the creator's signal mask: block everything around the
  // creation, so the thread never runs a single instruction with a signal deliverable.
  sigset_t all;
  sigset_t old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  for (int attempt = 0; attempt < 2; ++attempt) {
    const bool fifo = info.realtime() && !fifo_refused_;
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setstack(&attr, stack, stride_ - page);
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    const sched_param param{fifo ? info.priority : 0};
    pthread_attr_setschedpolicy(&attr, fifo ? SCHED_FIFO : SCHED_OTHER);
    pthread_attr_setschedparam(&attr, &param);
    cpu_set_t cpus;
    if (cpu >= 0) {
      CPU_ZERO(&cpus);
      CPU_SET(static_cast<unsigned>(cpu), &cpus);
      pthread_attr_setaffinity_np(&attr, sizeof(cpus), &cpus);
    }
    const int err = config.hooks.create_thread(&w.thread, &attr, &Executive::thread_main, &w);
    pthread_attr_destroy(&attr);
    if (err == 0 || err != EPERM || !fifo) {
      pthread_sigmask(SIG_SETMASK, &old, nullptr);
    }
    if (err == 0) {
      w.created = true;
      return SchedError::kOk;
    }
    if (err != EPERM || fifo_refused_) {
      std::fprintf(stderr, "terrastat executive: creating task %s: %s\n", info.name.data(),
                   std::strerror(err));
      return err == EINVAL && cpu >= 0 ? SchedError::kBadCpu : SchedError::kThreadCreate;
    }
    rt_.fifo_errno = err;
    if (!config.allow_non_rt) {
      pthread_sigmask(SIG_SETMASK, &old, nullptr);
      std::fprintf(stderr, "terrastat executive: SCHED_FIFO priority %d refused: %s\n",
                   info.priority, std::strerror(err));
      return SchedError::kRealtimeRefused;
    }
    warn_non_rt("SCHED_FIFO", err);
    fifo_refused_ = true;  // and retry this task, and create the rest, at SCHED_OTHER
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return SchedError::kThreadCreate;
}

SchedError Executive::init(const ExecutiveConfig& config) noexcept {
  if (state_.load() != kIdle || table_.frozen()) {
    return SchedError::kAlreadyStarted;
  }
  log_enabled_ = config.audit_log_dir != nullptr || config.audit_log_path != nullptr;
  stop_timeout_ns_ = std::max<TimeNs>(config.stop_timeout_ns, 0);
  audit_sync_period_ns_ = config.audit_sync_period_ns;
  SchedError e = log_enabled_ ? add_log_task(config) : SchedError::kOk;
  if (e == SchedError::kOk) {
    e = table_.freeze(config.top_priority);
  }
  background_cpu_ = config.background_cpu == ExecutiveConfig::kAutoCpu
                        ? pick_non_rt_cpu(table_.tasks())
                        : std::max(config.background_cpu, -1);
  if (e == SchedError::kOk) {
    e = lock_memory(config);
  }
  if (e == SchedError::kOk) {
    hold_dma_latency(config.cpu_dma_latency_us);
    e = allocate_stacks(config.stack_bytes);
  }
  if (e != SchedError::kOk) {
    return e;
  }
  state_.store(kParked, std::memory_order_release);
  for (std::uint32_t i = 0; i < table_.size() && e == SchedError::kOk; ++i) {
    e = create_thread(i, config);
  }
  rt_.fifo = e == SchedError::kOk && !fifo_refused_;
  if (e == SchedError::kOk && !wait_parked()) {
    e = SchedError::kThreadCreate;
  }
  if (e == SchedError::kOk && log_enabled_) {
    e = open_log(config);
  }
  if (e != SchedError::kOk) {
    stop();
  }
  return e;
}

std::uint32_t Executive::audit_flags() const noexcept {
  return (rt_.fifo ? 0U : kAuditFlagNonRtScheduling) |
         (rt_.memory_locked ? 0U : kAuditFlagMemoryNotLocked);
}

SchedError Executive::start(TimeNs epoch_ns) noexcept {
  if (state_.load(std::memory_order_acquire) != kParked) {
    return SchedError::kAlreadyStarted;
  }
  epoch_ = epoch_ns != 0 ? epoch_ns : now_ns() + 20 * kNsPerMs;
  log_.set_epoch(epoch_);  // a no-op without a log; a failure is counted in write_errors()
  // Release: the threads that acquire kRunning see epoch_.
  state_.store(kRunning, std::memory_order_release);
  wake_all(state_);
  return SchedError::kOk;
}

// init() returns only once every thread is parked at the start gate, so whatever a new
// thread does on its way there (its first page faults, TLS set-up) belongs to init.
bool Executive::wait_parked() noexcept {
  const TimeNs give_up = now_ns() + 5 * kNsPerS;
  while (parked_.load(std::memory_order_acquire) < table_.size()) {
    if (now_ns() > give_up) {
      std::fprintf(stderr, "terrastat executive: task threads did not start within 5 s\n");
      return false;
    }
    const timespec pause{0, 100'000};
    nanosleep(&pause, nullptr);
  }
  return true;
}

std::uint32_t Executive::abandoned_count() const noexcept {
  std::uint32_t n = 0;
  for (std::size_t i = 0; i < table_.size(); ++i) {
    n += workers_[i].abandoned ? 1U : 0U;
  }
  return n;
}

TaskProgress Executive::progress(std::size_t task) const noexcept {
  TaskProgress p;
  p.next_release_ns = tasks_[task].next_release.load(std::memory_order_acquire);
  p.job_start_ns = tasks_[task].job_start.load(std::memory_order_relaxed);
  p.jobs = audits_[task].jobs();
  p.deadline_misses = audits_[task].deadline_misses();
  return p;
}

}  // namespace terrastat::sched
