// Executive shutdown: stop() bounded by stop_timeout_ns even with a stuck job (its thread
// is abandoned, reported, and joined only by the destructor), then the audit log's final
// snapshot. Thread role: the thread that owns the Executive; blocking (1 ms naps).
#include <pthread.h>
#include <time.h>

#include <cstdio>

#include "sched/executive.hpp"
#include "sched/os_wait.hpp"

namespace terrastat::sched {

// Waits (1 ms naps: this is shutdown, not the periodic path) until every created thread
// has said it is exiting or `give_up_ns` has passed, then joins the ones that said so
// (their join returns at once) and marks the others abandoned.
void Executive::join_all(TimeNs give_up_ns) noexcept {
  for (;;) {
    bool all = true;
    for (std::size_t i = 0; i < table_.size(); ++i) {
      all = all && (!workers_[i].created || tasks_[i].exited.load(std::memory_order_acquire));
    }
    if (all || now_ns() >= give_up_ns) {
      break;
    }
    const timespec nap{0, 1'000'000};
    nanosleep(&nap, nullptr);
  }
  for (std::size_t i = 0; i < table_.size(); ++i) {
    Worker& w = workers_[i];
    if (!w.created) {
      continue;
    }
    if (tasks_[i].exited.load(std::memory_order_acquire)) {
      pthread_join(w.thread, nullptr);
      w.created = false;
      continue;
    }
    w.abandoned = true;
    const TimeNs since = tasks_[i].job_start.load(std::memory_order_relaxed);
    std::fprintf(stderr,
                 "terrastat executive: stop: task %s did not end within %.0f ms (job running "
                 "for %.0f ms); its thread is left behind\n",
                 table_[i].name.data(), static_cast<double>(stop_timeout_ns_) / 1e6,
                 since != 0 ? static_cast<double>(now_ns() - since) / 1e6 : 0.0);
  }
}

void Executive::join_abandoned() noexcept {
  for (std::size_t i = 0; i < table_.size(); ++i) {
    if (workers_[i].created) {
      pthread_join(workers_[i].thread, nullptr);
      workers_[i].created = false;
    }
  }
}

void Executive::write_final_snapshot() noexcept {
  // The writer's buffer belongs to the audit-log task while its thread lives.
  if (!log_.is_open() || workers_[log_task_].abandoned) {
    return;
  }
  log_.write_snapshot(audits(), now_ns());
  log_.sync();
}

void Executive::stop() noexcept {
  const TimeNs give_up = now_ns() + stop_timeout_ns_;
  const int s = state_.exchange(kStopping, std::memory_order_acq_rel);
  if (s == kIdle || s == kStopping) {
    if (s == kIdle) {
      state_.store(kIdle);
    }
    return;
  }
  wake_all(state_);  // cuts every release sleep short
  join_all(give_up);
  write_final_snapshot();
}

}  // namespace terrastat::sched
