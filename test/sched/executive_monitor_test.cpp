// The executive's threads as the firmware relies on them: every signal blocked, named
// after their task, background tasks at SCHED_OTHER away from the real-time CPU, a stuck
// job reported by a monitor task within one monitor period while it is stuck, and stop()
// returning within its bound anyway.
#include <catch2/catch.hpp>

#include <dirent.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <fstream>
#include <memory>
#include <set>
#include <string>

#include "sched/cpu_placement.hpp"
#include "sched/executive.hpp"
#include "sched/task_watch.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::kNsPerUs;
using terrastat::TimeNs;

namespace {

void sleep_ms(TimeNs ms) {
  const timespec t{static_cast<time_t>(ms / 1000), static_cast<long>((ms % 1000) * kNsPerMs)};
  nanosleep(&t, nullptr);
}

// What a task saw of its own thread on its first job.
struct Seen {
  std::atomic<int> jobs{0};
  std::atomic<int> blocked{-1};  // 1: SIGTERM, SIGINT, SIGHUP, SIGUSR1, SIGALRM all blocked
  std::atomic<int> policy{-1};
  std::atomic<int> cpu{-2};
};

void look(void* ctx, const JobContext&) noexcept {
  auto* s = static_cast<Seen*>(ctx);
  if (s->jobs.fetch_add(1) == 0) {
    sigset_t mask;
    pthread_sigmask(SIG_BLOCK, nullptr, &mask);
    const bool all = sigismember(&mask, SIGTERM) == 1 && sigismember(&mask, SIGINT) == 1 &&
                     sigismember(&mask, SIGHUP) == 1 && sigismember(&mask, SIGUSR1) == 1 &&
                     sigismember(&mask, SIGALRM) == 1;
    s->blocked.store(all ? 1 : 0);
    int policy = 0;
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    s->policy.store(policy);
  }
  s->cpu.store(sched_getcpu());
}

// Kernel thread names of this process, read from /proc (independent of pthread_getname_np).
std::set<std::string> thread_names() {
  std::set<std::string> names;
  DIR* d = opendir("/proc/self/task");
  REQUIRE(d != nullptr);
  for (const dirent* e = readdir(d); e != nullptr; e = readdir(d)) {
    if (e->d_name[0] == '.') {
      continue;
    }
    std::ifstream f(std::string("/proc/self/task/") + e->d_name + "/comm");
    std::string n;
    std::getline(f, n);
    names.insert(n);
  }
  closedir(d);
  return names;
}

bool sigterm_blocked_here() {
  sigset_t mask;
  pthread_sigmask(SIG_BLOCK, nullptr, &mask);
  return sigismember(&mask, SIGTERM) == 1;
}

}  // namespace

TEST_CASE("Executive threads: signals blocked, named, background at SCHED_OTHER",
          "[sched][exec][threads]") {
  std::array<Seen, 2> seen{};
  auto ex = std::make_unique<Executive>();
  REQUIRE(ex->add({.name = "rt-task-with-a-long-name",
                   .period_ns = 5 * kNsPerMs,
                   .entry = &look,
                   .context = &seen[0],
                   .cpu = 0}) == SchedError::kOk);
  REQUIRE(ex->add({.name = "bg",
                   .period_ns = 5 * kNsPerMs,
                   .entry = &look,
                   .context = &seen[1],
                   .task_class = TaskClass::kBackground}) == SchedError::kOk);
  ExecutiveConfig cfg;
  cfg.allow_non_rt = true;
  REQUIRE_FALSE(sigterm_blocked_here());
  REQUIRE(ex->init(cfg) == SchedError::kOk);
  // The creator's mask is restored: blocking was for the new threads only.
  REQUIRE_FALSE(sigterm_blocked_here());
  const std::set<std::string> names = thread_names();
  CHECK(names.count("rt-task-with-a-") == 1);  // the kernel keeps 15 bytes
  CHECK(names.count("bg") == 1);
  REQUIRE(ex->start() == SchedError::kOk);
  sleep_ms(60);
  ex->stop();
  REQUIRE(seen[0].jobs.load() > 0);
  REQUIRE(seen[1].jobs.load() > 0);
  REQUIRE(seen[0].blocked.load() == 1);
  REQUIRE(seen[1].blocked.load() == 1);
  REQUIRE(seen[1].policy.load() == SCHED_OTHER);
  if (ex->rt_status().fifo) {
    REQUIRE(seen[0].policy.load() == SCHED_FIFO);
  }
  REQUIRE(seen[0].cpu.load() == 0);
  cpu_set_t allowed;
  REQUIRE(sched_getaffinity(0, sizeof(allowed), &allowed) == 0);
  if (CPU_COUNT(&allowed) >= 2) {
    // The background task went to a CPU the pinned real-time task does not use.
    REQUIRE(seen[1].cpu.load() != 0);
    REQUIRE(seen[1].cpu.load() == pick_non_rt_cpu(ex->table().tasks()));
  } else {
    WARN("one CPU: background placement not checked");
  }
}

TEST_CASE("pick_non_rt_cpu: the highest allowed CPU no real-time task is pinned to",
          "[sched][exec][threads]") {
  std::array<TaskInfo, 3> t{};
  t[0].cpu = 3;
  t[1].cpu = 1;
  t[2].cpu = 2;
  t[2].task_class = TaskClass::kBackground;  // background pins do not reserve a CPU
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  for (const unsigned c : {0U, 1U, 2U, 3U}) {
    CPU_SET(c, &allowed);
  }
  REQUIRE(pick_non_rt_cpu(t, allowed) == 2);
  CPU_CLR(2, &allowed);
  REQUIRE(pick_non_rt_cpu(t, allowed) == 0);
  CPU_CLR(0, &allowed);
  REQUIRE(pick_non_rt_cpu(t, allowed) == -1);  // only real-time CPUs left
  t[0].cpu = -1;
  t[1].cpu = -1;
  CPU_SET(0, &allowed);
  REQUIRE(pick_non_rt_cpu(t, allowed) == -1);  // nothing pinned: no real-time CPU to avoid
}

namespace {

// A data task whose job number `stuck_job` blocks until released (a job stuck in a call
// that does not return), and a monitor task running TaskWatch every period.
struct StuckRig {
  std::atomic<bool> release_stuck{false};
  std::atomic<bool> in_stuck_job{false};
  std::atomic<std::uint64_t> stuck_job{5};
  Executive* ex = nullptr;
  TaskWatch watch;
  std::atomic<TimeNs> first_report_release{0};  // release of the monitor job that saw it
  std::atomic<int> unhealthy_seen{0};

  static void data(void* ctx, const JobContext& job) noexcept {
    auto* r = static_cast<StuckRig*>(ctx);
    if (job.job != r->stuck_job.load()) {
      return;
    }
    r->in_stuck_job.store(true);
    // Bounded for safety (10 s), released by the test long before.
    for (int k = 0; k < 10'000 && !r->release_stuck.load(); ++k) {
      const timespec t{0, 1'000'000};
      nanosleep(&t, nullptr);
    }
  }
  static void monitor(void* ctx, const JobContext& job) noexcept {
    auto* r = static_cast<StuckRig*>(ctx);
    if (!r->watch.check(*r->ex, Executive::now_ns())) {
      r->unhealthy_seen.fetch_add(1);
      if (r->watch.late(1) && r->first_report_release.load() == 0) {
        r->first_report_release.store(job.release_ns);
      }
    }
  }
};

}  // namespace

// The acceptance test of the firmware issue: a stuck task injected; the monitor reports it
// within one of its periods of the deadline passing, while the job is still stuck; stop()
// returns within its documented bound and reports the task; the thread is left behind.
TEST_CASE("Executive: a stuck job is seen by the monitor within one period; stop() is bounded",
          "[sched][exec][monitor]") {
  constexpr TimeNs kMonitorPeriod = 10 * kNsPerMs;
  constexpr TimeNs kDataPeriod = 5 * kNsPerMs;
  constexpr TimeNs kDataDeadline = 4 * kNsPerMs;
  auto rig = std::make_unique<StuckRig>();
  auto ex = std::make_unique<Executive>();
  rig->ex = ex.get();
  REQUIRE(ex->add({.name = "monitor",
                   .period_ns = kMonitorPeriod,
                   .entry = &StuckRig::monitor,
                   .context = rig.get(),
                   .task_class = TaskClass::kMonitor}) == SchedError::kOk);
  REQUIRE(ex->add({.name = "data",
                   .period_ns = kDataPeriod,
                   .deadline_ns = kDataDeadline,
                   .entry = &StuckRig::data,
                   .context = rig.get()}) == SchedError::kOk);
  ExecutiveConfig cfg;
  cfg.allow_non_rt = true;
  cfg.stop_timeout_ns = 100 * kNsPerMs;
  REQUIRE(ex->init(cfg) == SchedError::kOk);
  REQUIRE(ex->table()[0].priority > ex->table()[1].priority);  // monitor class on top
  REQUIRE(ex->start() == SchedError::kOk);
  // Job 5 of "data" is released at epoch + 25 ms; its deadline passes at + 29 ms.
  sleep_ms(150);
  REQUIRE(rig->in_stuck_job.load());
  const TaskProgress p = ex->progress(1);
  REQUIRE(p.job_start_ns != 0);  // it is running (stuck), not merely waiting
  const TimeNs stuck_release = ex->epoch_ns() + 5 * kDataPeriod;
  REQUIRE(p.next_release_ns == stuck_release);
  // Reported while stuck, by the first monitor release after the deadline: the monitor's
  // releases are on the grid epoch + k * 10 ms, so that one is at most one period later.
  const TimeNs reported = rig->first_report_release.load();
  REQUIRE(reported != 0);
  REQUIRE(rig->watch.late_release_ns(1) == stuck_release);
  REQUIRE(reported >= stuck_release);  // and not before the job was even released
  REQUIRE(reported <= stuck_release + kDataDeadline + kMonitorPeriod);
  REQUIRE(rig->watch.late_episodes(1) == 1);
  REQUIRE(rig->watch.late_episodes(0) == 0);  // the monitor itself is fine

  const TimeNs t0 = Executive::now_ns();
  ex->stop();
  const TimeNs took = Executive::now_ns() - t0;
  // Bound: stop_timeout_ns (100 ms) + one audit snapshot write (no log here); 50 ms margin
  // for this shared 2-core machine descheduling the calling thread.
  REQUIRE(took <= cfg.stop_timeout_ns + 50 * kNsPerMs);
  REQUIRE(took >= cfg.stop_timeout_ns);  // it did wait for the stuck job, as documented
  REQUIRE(ex->abandoned(1));
  REQUIRE_FALSE(ex->abandoned(0));
  REQUIRE(ex->abandoned_count() == 1);
  rig->release_stuck.store(true);
  ex.reset();  // the destructor joins the left-behind thread once its job returns
}

TEST_CASE("Executive: stop() does not wait out long periods", "[sched][exec][monitor]") {
  // Negative control for the wake-up: a 2 s period task is asleep when stop() comes; a
  // stop that only noticed at the next release would take ~2 s.
  auto rig = std::make_unique<StuckRig>();
  rig->stuck_job.store(~std::uint64_t{0});  // never stuck
  auto ex = std::make_unique<Executive>();
  REQUIRE(ex->add({.name = "slow",
                   .period_ns = 2'000 * kNsPerMs,
                   .entry = &StuckRig::data,
                   .context = rig.get()}) == SchedError::kOk);
  ExecutiveConfig cfg;
  cfg.allow_non_rt = true;
  REQUIRE(ex->init(cfg) == SchedError::kOk);
  REQUIRE(ex->start() == SchedError::kOk);
  sleep_ms(50);  // job 0 ran at +20 ms; the thread now sleeps until +2020 ms
  const TimeNs t0 = Executive::now_ns();
  ex->stop();
  REQUIRE(Executive::now_ns() - t0 < 50 * kNsPerMs);
  REQUIRE(ex->abandoned_count() == 0);
  REQUIRE(ex->audit(0).jobs() == 1);
}
