// bench_sched: release jitter of the executive beside cyclictest's, same period, same
// priority, same CPU, same background load, in the same run.
//
// Phase 1 runs the executive with a 'probe' task (period P, highest priority, ~20 us of
// work) and CPU-burning tasks below it, all pinned to one CPU, and reads the probe's
// release jitter (start - release) from its audit histogram. Phase 2 runs the burners
// alone one priority lower and cyclictest on the same CPU at the probe's priority and
// period, and reads its latency histogram (the same quantity: wake-up time minus the
// absolute release time). Target: executive p99 <= 1.5 x cyclictest p99.
//
// usage: bench_sched [--seconds S] [--period-us P] [--priority N] [--cpu C]
//                    [--audit-log PATH] [--allow-non-rt]
// The audit log at PATH is the bench's own scratch file: replaced every round.
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "sched/executive.hpp"

namespace {

using terrastat::kNsPerMs;
using terrastat::kNsPerUs;
using terrastat::TimeNs;
using namespace terrastat::sched;

struct Options {
  int seconds = 10;  // per side, split into `rounds` alternating phases
  int rounds = 5;
  int period_us = 1000;
  int priority = 80;
  int cpu = -1;  // default: the last CPU
  std::string audit_log = "/tmp/terrastat_bench_sched.audit";
  bool allow_non_rt = false;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--allow-non-rt") {
      o.allow_non_rt = true;
    } else if (a == "--rounds" && has_value) {
      o.rounds = std::atoi(argv[++i]);
    } else if (a == "--seconds" && has_value) {
      o.seconds = std::atoi(argv[++i]);
    } else if (a == "--period-us" && has_value) {
      o.period_us = std::atoi(argv[++i]);
    } else if (a == "--priority" && has_value) {
      o.priority = std::atoi(argv[++i]);
    } else if (a == "--cpu" && has_value) {
      o.cpu = std::atoi(argv[++i]);
    } else if (a == "--audit-log" && has_value) {
      o.audit_log = argv[++i];
    } else {
      std::fprintf(stderr, "bench_sched: bad argument '%s'\n", a.c_str());
      return false;
    }
  }
  if (o.cpu < 0) {
    o.cpu = static_cast<int>(sysconf(_SC_NPROCESSORS_ONLN)) - 1;
  }
  return o.rounds > 0 && o.seconds >= o.rounds && o.period_us >= 50 && o.priority >= 3 &&
         o.priority <= 99;
}

void burn_cpu(TimeNs ns) noexcept {
  timespec t0{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
  for (;;) {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    if ((t.tv_sec - t0.tv_sec) * terrastat::kNsPerS + (t.tv_nsec - t0.tv_nsec) >= ns) {
      return;
    }
  }
}

// Context of a synthetic task: how much CPU each job burns.
struct Burn {
  TimeNs ns;
};
void burn_entry(void* ctx, const JobContext&) noexcept { burn_cpu(static_cast<Burn*>(ctx)->ns); }

Burn g_probe{20 * kNsPerUs};
Burn g_burn_a{2 * kNsPerMs};   // 10 ms period: 20 % of the CPU
Burn g_burn_b{10 * kNsPerMs};  // 50 ms period: 20 %

void add_burners(Executive& ex, int cpu) {
  ex.add({.name = "burn-10ms",
          .period_ns = 10 * kNsPerMs,
          .entry = &burn_entry,
          .context = &g_burn_a,
          .cpu = cpu});
  ex.add({.name = "burn-50ms",
          .period_ns = 50 * kNsPerMs,
          .entry = &burn_entry,
          .context = &g_burn_b,
          .cpu = cpu});
}

void sleep_s(int s) {
  const timespec t{s, 0};
  nanosleep(&t, nullptr);
}

// Latency samples in 1 us buckets (cyclictest's resolution; the executive's log-linear
// bins are finer than 1 us up to 16 us and are folded in at their midpoints above).
struct Samples {
  std::vector<std::uint64_t> us;
  double max_us = 0.0;
  void add(std::size_t bucket, std::uint64_t n) {
    us.resize(std::max(us.size(), bucket + 1));
    us[bucket] += n;
  }
  [[nodiscard]] std::uint64_t total() const {
    std::uint64_t t = 0;
    for (const std::uint64_t n : us) {
      t += n;
    }
    return t;
  }
  // Smallest bucket with at least q of the samples at or below it.
  [[nodiscard]] double quantile(double q) const {
    const auto want = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(total())));
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < us.size(); ++b) {
      seen += us[b];
      if (seen >= want) {
        return static_cast<double>(b);
      }
    }
    return max_us;
  }
};

struct ExecResult {
  std::uint64_t misses = 0;
  std::uint64_t skipped = 0;
  bool fifo = false;
  bool locked = false;
  bool dma = false;
};

bool run_executive(const Options& o, int round_s, Samples& out, ExecResult& r) {
  auto ex = std::make_unique<Executive>();
  ex->add({.name = "probe",
           .period_ns = o.period_us * kNsPerUs,
           .entry = &burn_entry,
           .context = &g_probe,
           .cpu = o.cpu});
  add_burners(*ex, o.cpu);
  ExecutiveConfig cfg;
  cfg.top_priority = o.priority;
  cfg.allow_non_rt = o.allow_non_rt;
  // The executive never overwrites a log; this file is the bench's own, one per round.
  std::remove(o.audit_log.c_str());
  cfg.audit_log_path = o.audit_log.c_str();
  if (const SchedError e = ex->init(cfg); e != SchedError::kOk) {
    std::fprintf(stderr, "bench_sched: init: %.*s\n", static_cast<int>(to_string(e).size()),
                 to_string(e).data());
    return false;
  }
  ex->start();
  sleep_s(round_s);
  ex->stop();
  auto c = std::make_unique<TaskAuditCounts>();
  ex->audit(0).snapshot(*c);
  for (std::size_t b = 0; b < kHistBins; ++b) {
    if (c->jitter.bins[b] == 0) {
      continue;  // (and never size the vector for empty top bins)
    }
    const TimeNs mid = (hist_bin_low(b) + hist_bin_high(b)) / 2;
    out.add(static_cast<std::size_t>(mid / kNsPerUs), c->jitter.bins[b]);
  }
  out.max_us = std::max(out.max_us, static_cast<double>(c->max_jitter_ns) / 1e3);
  for (std::size_t i = 0; i < ex->table().size(); ++i) {
    r.misses += ex->audit(i).deadline_misses();
    r.skipped += ex->audit(i).skipped_releases();
  }
  r.fifo = ex->rt_status().fifo;
  r.locked = ex->rt_status().memory_locked;
  r.dma = ex->rt_status().dma_latency_held;
  return true;
}

// cyclictest's histogram: lines "LATENCY_US COUNT" (1 us buckets), then '#' summary lines.
bool parse_cyclictest(std::FILE* pipe, Samples& out) {
  const std::uint64_t before = out.total();
  char line[256];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    unsigned long us = 0;
    unsigned long long n = 0;
    if (line[0] != '#' && std::sscanf(line, "%lu %llu", &us, &n) == 2 && n != 0 && us < 1'000'000) {
      out.add(us, n);
    } else if (std::strncmp(line, "# Max Latencies:", 16) == 0) {
      out.max_us = std::max(out.max_us, std::atof(line + 16));
    }
  }
  return out.total() > before;
}

bool run_cyclictest(const Options& o, int round_s, Samples& out) {
  auto ex = std::make_unique<Executive>();
  add_burners(*ex, o.cpu);
  ExecutiveConfig cfg;
  cfg.top_priority = o.priority - 1;  // the same load, below cyclictest as below the probe
  cfg.allow_non_rt = o.allow_non_rt;
  if (ex->init(cfg) != SchedError::kOk) {
    return false;
  }
  const std::string cmd = "cyclictest -q -m -t 1 -h 20000 -p " + std::to_string(o.priority) +
                          " -i " + std::to_string(o.period_us) + " -a " + std::to_string(o.cpu) +
                          " -D " + std::to_string(round_s) + " 2>/dev/null";
  ex->start();
  std::FILE* pipe = popen(cmd.c_str(), "r");
  const bool ok = pipe != nullptr && parse_cyclictest(pipe, out);
  if (pipe != nullptr) {
    pclose(pipe);
  }
  ex->stop();
  return ok;
}

void print(const char* who, const Samples& s) {
  std::printf("%s_p50: %.1f us\n%s_p99: %.1f us\n%s_max: %.1f us\n%s_samples: %llu cycles\n", who,
              s.quantile(0.5), who, s.quantile(0.99), who, s.max_us, who,
              static_cast<unsigned long long>(s.total()));
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr,
                 "usage: bench_sched [--seconds S] [--rounds R] [--period-us P>=50] "
                 "[--priority 3..99] [--cpu C] [--audit-log PATH] [--allow-non-rt]\n");
    return 2;
  }
  std::printf(
      "bench_period: %d us\nbench_priority: %d fifo\nbench_cpu: %d index\n"
      "bench_seconds: %d s\nbench_rounds: %d rounds\n",
      o.period_us, o.priority, o.cpu, o.seconds, o.rounds);
  // Alternating rounds, so that background load that comes and goes on a shared machine
  // falls on both sides alike.
  const int round_s = o.seconds / o.rounds;
  Samples exec;
  Samples cyc;
  ExecResult r;
  for (int k = 0; k < o.rounds; ++k) {
    if (!run_executive(o, round_s, exec, r)) {
      return 1;
    }
    if (!run_cyclictest(o, round_s, cyc)) {
      std::printf(
          "cyclictest: no samples (not installed: tools/scripts/install-deps.sh bench; "
          "or its SCHED_FIFO/mlockall refused)\n");
      return 1;
    }
  }
  std::printf("rt_fifo: %d bool\nrt_memory_locked: %d bool\nrt_cpu_dma_latency_held: %d bool\n",
              r.fifo ? 1 : 0, r.locked ? 1 : 0, r.dma ? 1 : 0);
  print("exec_release_jitter", exec);
  std::printf(
      "exec_deadline_misses: %llu jobs\nexec_skipped_releases: %llu releases\n"
      "exec_audit_log: %s path (last round)\n",
      static_cast<unsigned long long>(r.misses), static_cast<unsigned long long>(r.skipped),
      o.audit_log.c_str());
  print("cyclictest_latency", cyc);
  const double ratio = exec.quantile(0.99) / std::max(cyc.quantile(0.99), 1.0);
  std::printf("jitter_p99_ratio: %.2f x (target <= 1.5)\n", ratio);
  return 0;
}
