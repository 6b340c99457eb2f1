#include "sched/rta.hpp"

#include <cmath>

namespace terrastat::sched {
namespace {

constexpr std::uint32_t kMaxIterations = 100'000;

// Checked int64 arithmetic: an input near the type's range (a huge blocking term, a
// corrupt WCET) must give "not schedulable", never a wrapped, small, "schedulable" sum.
bool add(TimeNs a, TimeNs b, TimeNs& out) noexcept { return !__builtin_add_overflow(a, b, &out); }
bool mul(TimeNs a, TimeNs b, TimeNs& out) noexcept { return !__builtin_mul_overflow(a, b, &out); }

// ceil((w + j) / t) * c + acc, or false on overflow (all operands >= 0, t > 0).
bool add_interference(TimeNs w, TimeNs j, TimeNs t, TimeNs c, TimeNs& acc) noexcept {
  TimeNs x = 0;
  TimeNs term = 0;
  return add(w, j, x) && mul(x / t + (x % t != 0 ? 1 : 0), c, term) && add(acc, term, acc);
}

RtaResult analyse_one(std::span<const RtaTask> tasks, std::size_t i) noexcept {
  const RtaTask& t = tasks[i];
  RtaResult r;
  for (std::size_t j = 0; j <= i; ++j) {
    if (tasks[j].period_ns <= 0 || tasks[j].wcet_ns < 0 || tasks[j].blocking_ns < 0 ||
        tasks[j].jitter_ns < 0) {
      return r;  // not analysable: reported as not schedulable
    }
  }
  TimeNs base = 0;
  if (!add(t.wcet_ns, t.blocking_ns, base)) {
    r.overflow = true;
    return r;
  }
  TimeNs w = base;
  // Bounded: w grows by at least 1 ns per pass until it converges or passes D.
  while (r.iterations < kMaxIterations) {
    ++r.iterations;
    TimeNs next = base;
    for (std::size_t j = 0; j < i && !r.overflow; ++j) {
      r.overflow =
          !add_interference(w, tasks[j].jitter_ns, tasks[j].period_ns, tasks[j].wcet_ns, next);
    }
    if (r.overflow) {
      return r;
    }
    const bool converged = next == w;
    w = next;
    if (converged || w > t.deadline_ns - t.jitter_ns) {
      break;
    }
  }
  if (!add(w, t.jitter_ns, r.response_ns)) {
    r.overflow = true;
    r.response_ns = 0;
    return r;
  }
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
