#include "sched/virtual_executive.hpp"

#include <time.h>

#include <algorithm>
#include <limits>

#include "sched/os_wait.hpp"
#include "sched/release_logic.hpp"

namespace terrastat::sched {
namespace {

constexpr TimeNs kNever = std::numeric_limits<TimeNs>::max();

}  // namespace

VirtualExecutive::VirtualExecutive(const TaskTable& table, TimeNs epoch_ns) noexcept
    : table_(table), now_(epoch_ns) {
  for (std::size_t i = 0; i < table_.size(); ++i) {
    jobs_[i].next_release = first_release(table_[i], epoch_ns);
  }
}

void VirtualExecutive::release_due() noexcept {
  for (std::size_t i = 0; i < table_.size(); ++i) {
    Job& j = jobs_[i];
    if (!j.active && j.next_release <= now_) {
      j.active = true;
      j.started = false;
    }
  }
}

int VirtualExecutive::highest_ready() const noexcept {
  for (const std::uint32_t i : table_.by_priority()) {
    if (jobs_[i].active) {
      return static_cast<int>(i);
    }
  }
  return -1;
}

TimeNs VirtualExecutive::next_pending_release() const noexcept {
  TimeNs t = kNever;
  for (std::size_t i = 0; i < table_.size(); ++i) {
    if (!jobs_[i].active) {
      t = std::min(t, jobs_[i].next_release);
    }
  }
  return t;
}

void VirtualExecutive::start_job(std::uint32_t task) noexcept {
  const TaskInfo& info = table_[task];
  Job& j = jobs_[task];
  const JobContext ctx{task, j.number, j.next_release, j.next_release + info.deadline_ns};
  j.started = true;
  j.start = now_;
  if (info.cost != nullptr) {
    info.entry(info.context, ctx);
    j.exec = std::max<TimeNs>(info.cost(info.context, ctx), 0);
  } else {
    const TimeNs cpu0 = thread_cpu_now_ns();
    info.entry(info.context, ctx);
    j.exec = thread_cpu_now_ns() - cpu0;
  }
  j.remaining = j.exec;
}

void VirtualExecutive::finish_job(std::uint32_t task) noexcept {
  Job& j = jobs_[task];
  const JobTimes t{j.next_release, j.start, now_, j.exec};
  j.next_release = complete_job(table_[task], audits_[task], t);
  j.active = false;
  ++j.number;
}

void VirtualExecutive::run_until(TimeNs end_ns) noexcept {
  // Each pass either finishes a job, starts one, or advances time to the next event, so
  // the loop ends after a number of passes bounded by the events before end_ns.
  while (now_ < end_ns) {
    release_due();
    const int ready = highest_ready();
    if (ready < 0) {
      now_ = std::min(end_ns, next_pending_release());
      continue;
    }
    const auto task = static_cast<std::uint32_t>(ready);
    if (ready != running_) {
      ++switches_;
      running_ = ready;
    }
    Job& j = jobs_[task];
    if (!j.started) {
      start_job(task);
    }
    const TimeNs event = std::min(end_ns, next_pending_release());
    const TimeNs slice = std::min(j.remaining, event - now_);
    j.remaining -= slice;
    now_ += slice;
    if (j.remaining == 0) {
      finish_job(task);
      running_ = -1;
    }
  }
}

}  // namespace terrastat::sched
