#include "sched/worker_thread.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "sched/os_hooks.hpp"
#include "sched/os_wait.hpp"

namespace terrastat::sched {

WorkerThread::~WorkerThread() {
  stop();
  if (created_) {
    pthread_join(thread_, nullptr);  // a left-behind thread: see the header
    created_ = false;
  }
  if (stack_ != nullptr) {
    ::munmap(stack_, stack_bytes_);
  }
}

SchedError WorkerThread::allocate_stack(std::size_t bytes) noexcept {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t usable = (std::max(bytes, min_stack_bytes()) + page - 1) / page * page;
  stack_bytes_ = usable + page;  // + a guard page below the stack
  void* p = ::mmap(nullptr, stack_bytes_, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS | MAP_STACK | MAP_POPULATE, -1, 0);
  if (p == MAP_FAILED) {
    return SchedError::kStackAllocation;
  }
  ::mprotect(p, page, PROT_NONE);
  stack_ = p;
  return SchedError::kOk;
}

SchedError WorkerThread::start(const WorkerConfig& config, WorkerEntry entry,
                               void* context) noexcept {
  if (created_ || stack_ != nullptr) {
    return SchedError::kAlreadyStarted;
  }
  if (config.name.empty() || config.name.find('\0') != std::string_view::npos) {
    return SchedError::kBadName;
  }
  if (entry == nullptr) {
    return SchedError::kNoEntry;
  }
  if (config.cpu < -1 || config.cpu >= CPU_SETSIZE) {
    return SchedError::kBadCpu;
  }
  std::memcpy(name_, config.name.data(), std::min(config.name.size(), sizeof(name_) - 1));
  entry_ = entry;
  context_ = context;
  stop_timeout_ns_ = std::max<TimeNs>(config.stop_timeout_ns, 0);
  if (const SchedError e = allocate_stack(config.stack_bytes); e != SchedError::kOk) {
    return e;
  }
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstack(&attr, static_cast<char*>(stack_) + page, stack_bytes_ - page);
  pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
  const sched_param param{0};
  pthread_attr_setschedpolicy(&attr, SCHED_OTHER);
  pthread_attr_setschedparam(&attr, &param);
  cpu_set_t cpus;
  if (config.cpu >= 0) {
    CPU_ZERO(&cpus);
    CPU_SET(static_cast<unsigned>(config.cpu), &cpus);
    pthread_attr_setaffinity_np(&attr, sizeof(cpus), &cpus);
  }
  // Inherited by the new thread: no signal is ever deliverable to it.
  sigset_t all;
  sigset_t old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old);
  const int err = pthread_create(&thread_, &attr, &WorkerThread::trampoline, this);
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  pthread_attr_destroy(&attr);
  if (err != 0) {
    std::fprintf(stderr, "terrastat worker %s: pthread_create: %s\n", name_, std::strerror(err));
    return err == EINVAL && config.cpu >= 0 ? SchedError::kBadCpu : SchedError::kThreadCreate;
  }
  created_ = true;
  return SchedError::kOk;
}

void* WorkerThread::trampoline(void* self) noexcept {
  auto* w = static_cast<WorkerThread*>(self);
  pthread_setname_np(pthread_self(), w->name_);
  w->entry_(w->context_, *w);
  w->cpu_ns_.store(thread_cpu_now_ns(), std::memory_order_relaxed);
  w->exited_.store(true, std::memory_order_release);  // stop() may join us now
  return nullptr;
}

// seq_cst on sleeping_ and seq_ in both notify() and wait_until() (a Dekker pair): either
// the notifier sees sleeping_ and wakes, or the worker sees the new seq_ and does not
// sleep. The futex re-checks seq_ in the kernel, closing the gap between that check and
// the sleep itself.
void WorkerThread::notify() noexcept {
  notifications_.fetch_add(1, std::memory_order_relaxed);
  seq_.fetch_add(1, std::memory_order_seq_cst);
  if (sleeping_.load(std::memory_order_seq_cst)) {
    wakeups_.fetch_add(1, std::memory_order_relaxed);
    wake_all(seq_);
  }
}

bool WorkerThread::wait_until(TimeNs deadline_ns) noexcept {
  int now_seq = seq_.load(std::memory_order_acquire);
  if (now_seq == seen_ && !stop_requested()) {
    sleeping_.store(true, std::memory_order_seq_cst);
    now_seq = seq_.load(std::memory_order_seq_cst);
    if (now_seq == seen_ && !stop_requested()) {
      sched::wait_until(seq_, seen_, deadline_ns);  // os_wait.hpp: ends at a change or the deadline
      now_seq = seq_.load(std::memory_order_acquire);
    }
    sleeping_.store(false, std::memory_order_relaxed);
  }
  seen_ = now_seq;
  return !stop_requested();
}

bool WorkerThread::stop() noexcept {
  if (!created_) {
    return true;
  }
  if (abandoned_) {
    return false;
  }
  const TimeNs give_up = monotonic_now_ns() + stop_timeout_ns_;
  stop_.store(true, std::memory_order_release);
  seq_.fetch_add(1, std::memory_order_seq_cst);
  wake_all(seq_);
  // 1 ms naps: shutdown, not a periodic path.
  while (!exited_.load(std::memory_order_acquire) && monotonic_now_ns() < give_up) {
    const timespec nap{0, 1'000'000};
    nanosleep(&nap, nullptr);
  }
  if (!exited_.load(std::memory_order_acquire)) {
    abandoned_ = true;
    std::fprintf(stderr,
                 "terrastat worker %s: did not stop within %.0f ms; its thread is left behind\n",
                 name_, static_cast<double>(stop_timeout_ns_) / 1e6);
    return false;
  }
  pthread_join(thread_, nullptr);
  created_ = false;
  return true;
}

}  // namespace terrastat::sched
