// The body of every task thread of the Executive: parked until start(), then the periodic
// loop (sleep to the release, run the job, audit it, compute the next release by the rule
// both executives share, sched/release_logic.hpp). Thread role: the task's own thread; no
// allocation, no lock, no blocking call other than the release sleep.
#include <pthread.h>

#include <array>
#include <cstring>

#include "sched/executive.hpp"
#include "sched/os_wait.hpp"
#include "sched/release_logic.hpp"

namespace terrastat::sched {

void* Executive::thread_main(void* arg) noexcept {
  auto* w = static_cast<Worker*>(arg);
  Executive& self = *w->self;
  // The kernel keeps 15 bytes of a thread name; prctl on ourselves, no allocation.
  std::array<char, 16> name{};
  std::memcpy(name.data(), self.table_[w->task].name.data(), name.size() - 1);
  pthread_setname_np(pthread_self(), name.data());
  self.run_task(w->task);
  self.tasks_[w->task].thread_cpu_ns.store(thread_cpu_now_ns(), std::memory_order_relaxed);
  // Release: everything the thread did (its CPU time above included) happens before stop()
  // or thread_cpu_ns() sees it gone.
  self.tasks_[w->task].exited.store(true, std::memory_order_release);
  return nullptr;
}

void Executive::log_entry(void* context, const JobContext& job) noexcept {
  auto* self = static_cast<Executive*>(context);
  self->log_.write_snapshot(self->audits(), job.release_ns);
  if (job.release_ns - self->last_sync_ns_ >= self->audit_sync_period_ns_) {
    self->log_.sync();  // may block on the disk: this task is SCHED_OTHER, never real-time
    self->last_sync_ns_ = job.release_ns;
  }
}

// Returns false when the executive is stopping.
bool Executive::sleep_until(std::uint32_t task, TimeNs t) noexcept {
  const WaitResult r = wait_until(state_, kRunning, t);
  if (r == WaitResult::kError) {
    std::atomic<std::uint64_t>& n = tasks_[task].sleep_errors;
    n.store(n.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
  return state_.load(std::memory_order_relaxed) == kRunning;
}

void Executive::run_task(std::uint32_t task) noexcept {
  parked_.fetch_add(1, std::memory_order_acq_rel);
  int s = state_.load(std::memory_order_acquire);
  while (s == kParked) {  // the parked phase is init, not the periodic path
    wait_until(state_, kParked, now_ns() + kNsPerS);
    s = state_.load(std::memory_order_acquire);
  }
  if (s != kRunning) {
    return;
  }
  const TaskInfo& info = table_[task];
  Published& pub = tasks_[task];
  TimeNs release = first_release(info, epoch_);
  pub.next_release.store(release, std::memory_order_release);
  if (task == log_task_) {
    last_sync_ns_ = release;
  }
  for (std::uint64_t job = 0; sleep_until(task, release); ++job) {
    JobTimes t;
    t.release_ns = release;
    t.start_ns = now_ns();
    pub.job_start.store(t.start_ns, std::memory_order_relaxed);
    const TimeNs cpu0 = thread_cpu_now_ns();
    info.entry(info.context, {task, job, release, release + info.deadline_ns});
    t.exec_ns = thread_cpu_now_ns() - cpu0;
    t.end_ns = now_ns();
    release = complete_job(info, audits_[task], t);
    pub.next_release.store(release, std::memory_order_release);  // see progress()
    pub.job_start.store(0, std::memory_order_relaxed);
  }
}

}  // namespace terrastat::sched
