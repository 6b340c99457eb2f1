#include "sched/rta.hpp"

#include <cmath>

namespace terrastat::sched {
namespace {

constexpr std::uint32_t kMaxIterations = 100'000;

constexpr TimeNs ceil_div(TimeNs a, TimeNs b) noexcept { return (a + b - 1) / b; }

RtaResult analyse_one(std::span<const RtaTask> tasks, std::size_t i) noexcept {
  const RtaTask& t = tasks[i];
  RtaResult r;
  for (std::size_t j = 0; j <= i; ++j) {
    if (tasks[j].period_ns <= 0 || tasks[j].wcet_ns < 0) {
      return r;  // not analysable: reported as not schedulable
    }
  }
  TimeNs w = t.wcet_ns + t.blocking_ns;
  // Bounded: w grows by at least 1 ns per pass until it converges or passes D.
  while (r.iterations < kMaxIterations) {
    ++r.iterations;
    TimeNs next = t.wcet_ns + t.blocking_ns;
    for (std::size_t j = 0; j < i; ++j) {
      next += ceil_div(w + tasks[j].jitter_ns, tasks[j].period_ns) * tasks[j].wcet_ns;
    }
    const bool converged = next == w;
    w = next;
    if (converged || w + t.jitter_ns > t.deadline_ns) {
      break;
    }
  }
  r.response_ns = w + t.jitter_ns;
  r.slack_ns = t.deadline_ns - r.response_ns;
  r.schedulable = r.response_ns <= t.deadline_ns && r.iterations < kMaxIterations;
  return r;
}

}  // namespace

double liu_layland_bound(std::size_t n) noexcept {
  if (n == 0) {
    return 1.0;
  }
  const double k = static_cast<double>(n);
  return k * (std::pow(2.0, 1.0 / k) - 1.0);
}

double utilisation(std::span<const RtaTask> tasks) noexcept {
  double u = 0.0;
  for (const RtaTask& t : tasks) {
    u += static_cast<double>(t.wcet_ns) / static_cast<double>(t.period_ns);
  }
  return u;
}

bool response_time_analysis(std::span<const RtaTask> tasks, std::span<RtaResult> out) noexcept {
  bool all = true;
  for (std::size_t i = 0; i < tasks.size() && i < out.size(); ++i) {
    out[i] = analyse_one(tasks, i);
    all = all && out[i].schedulable;
  }
  return all;
}

}  // namespace terrastat::sched
