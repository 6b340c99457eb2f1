#pragma once
// Live timing audit of one task: counters, observed maxima and histograms, written only by
// the thread that runs the task and read by anyone (the audit logger, a test, a monitor)
// without locks. All atomics are relaxed: every field is individually exact and
// monotonic; the fields are not one consistent instant, and nothing else is published
// through them.
#include <atomic>
#include <cstdint>

#include "core/common/time.hpp"
#include "sched/histogram.hpp"

namespace terrastat::sched {

// Timestamps of one finished job on the executive's clock.
struct JobTimes {
  TimeNs release_ns = 0;
  TimeNs start_ns = 0;
  TimeNs end_ns = 0;
  TimeNs exec_ns = 0;  // CPU time of the job (threads) or its modelled cost (virtual)
};

// Plain copy of a TaskAudit, as logged and as analysed.
struct TaskAuditCounts {
  std::uint64_t jobs = 0;
  std::uint64_t deadline_misses = 0;   // end > release + deadline
  std::uint64_t budget_overruns = 0;   // exec > budget
  std::uint64_t skipped_releases = 0;  // releases that passed while the job still ran
  std::uint64_t clock_anomalies = 0;   // start before release or end before start
  TimeNs max_exec_ns = 0;              // observed WCET
  TimeNs max_response_ns = 0;
  TimeNs max_jitter_ns = 0;
  TimeNs total_exec_ns = 0;  // for utilisation
  TimeNs first_release_ns = 0;
  TimeNs last_end_ns = 0;
  HistogramCounts exec;
  HistogramCounts response;
  HistogramCounts jitter;
};

class TaskAudit {
 public:
  // Writer only (the task's thread).
  void record(const JobTimes& t, TimeNs deadline_ns, TimeNs budget_ns) noexcept;
  void add_skipped(std::uint64_t n) noexcept { bump(skipped_releases_, n); }

  // Any thread.
  void snapshot(TaskAuditCounts& out) const noexcept;
  [[nodiscard]] std::uint64_t jobs() const noexcept {
    return jobs_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t deadline_misses() const noexcept {
    return deadline_misses_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t skipped_releases() const noexcept {
    return skipped_releases_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t budget_overruns() const noexcept {
    return budget_overruns_.load(std::memory_order_relaxed);
  }

 private:
  // Single writer: load + store is an exact increment without a locked instruction.
  template <typename U>
  static void bump(std::atomic<U>& a, U n) noexcept {
    a.store(a.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
  static void raise(std::atomic<TimeNs>& a, TimeNs v) noexcept {
    if (v > a.load(std::memory_order_relaxed)) {
      a.store(v, std::memory_order_relaxed);
    }
  }

  std::atomic<std::uint64_t> jobs_{0};
  std::atomic<std::uint64_t> deadline_misses_{0};
  std::atomic<std::uint64_t> budget_overruns_{0};
  std::atomic<std::uint64_t> skipped_releases_{0};
  std::atomic<std::uint64_t> clock_anomalies_{0};
  std::atomic<TimeNs> max_exec_{0};
  std::atomic<TimeNs> max_response_{0};
  std::atomic<TimeNs> max_jitter_{0};
  std::atomic<TimeNs> total_exec_{0};
  std::atomic<TimeNs> first_release_{0};
  std::atomic<TimeNs> last_end_{0};
  Histogram exec_;
  Histogram response_;
  Histogram jitter_;
};

}  // namespace terrastat::sched
