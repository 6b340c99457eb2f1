// The threaded executive on the real clock. Timing here is not deterministic, so these
// tests check properties that must hold whatever the load: releases on the absolute grid,
// counts consistent with the elapsed time, misses and skips counted when a job is made to
// overrun, the privilege policy, and zero heap use after init.
#include <catch2/catch.hpp>

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <filesystem>
#include <memory>
#include <string>

#include "sched/audit_log.hpp"
#include "sched/executive.hpp"
#include "test/support/alloc_counter.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::kNsPerUs;
using terrastat::TimeNs;

namespace {

// Per-task observations, written only by the task's own thread (lock-free, no heap).
struct Probe {
  std::atomic<std::uint64_t> jobs{0};
  std::atomic<std::uint64_t> off_grid{0};  // releases not on epoch + offset + k T
  std::atomic<int> policy{-1};
  std::atomic<int> priority{-1};
  std::atomic<int> cpu_seen{-2};  // a CPU the task ran on (last job), -2 before any
  TimeNs epoch = 0;
  TimeNs period = 0;
  TimeNs burn_ns = 0;
  std::int64_t long_job = -1;
  TimeNs long_burn_ns = 0;
};

void burn(TimeNs ns) noexcept {
  timespec t0{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t0);
  const TimeNs start = t0.tv_sec * terrastat::kNsPerS + t0.tv_nsec;
  for (;;) {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    if (t.tv_sec * terrastat::kNsPerS + t.tv_nsec - start >= ns) {
      return;
    }
  }
}

void probe_entry(void* ctx, const JobContext& job) noexcept {
  auto* p = static_cast<Probe*>(ctx);
  if (p->jobs.load(std::memory_order_relaxed) == 0) {
    int policy = 0;
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    p->policy.store(policy);
    p->priority.store(param.sched_priority);
  }
  const TimeNs e = p->epoch;  // set before start(), read after the start gate's acquire
  if (e != 0 && (job.release_ns - e) % p->period != 0) {
    p->off_grid.fetch_add(1, std::memory_order_relaxed);
  }
  p->cpu_seen.store(sched_getcpu(), std::memory_order_relaxed);
  p->jobs.fetch_add(1, std::memory_order_relaxed);
  burn(static_cast<std::int64_t>(job.job) == p->long_job ? p->long_burn_ns : p->burn_ns);
}

TaskSpec spec(const char* name, TimeNs period, Probe& p, TimeNs burn_ns) {
  p.period = period;
  p.burn_ns = burn_ns;
  TaskSpec s;
  s.name = name;
  s.period_ns = period;
  s.entry = &probe_entry;
  s.context = &p;
  return s;
}

void sleep_ms(TimeNs ms) {
  const timespec t{static_cast<time_t>(ms / 1000), static_cast<long>((ms % 1000) * kNsPerMs)};
  nanosleep(&t, nullptr);
}

// Fake privileged calls that refuse like an unprivileged container.
int refuse_lock() noexcept { return EPERM; }
int no_lock() noexcept { return 0; }
int refuse_fifo(pthread_t* t, const pthread_attr_t* attr, void* (*fn)(void*), void* arg) noexcept {
  int policy = SCHED_OTHER;
  pthread_attr_getschedpolicy(attr, &policy);
  return policy == SCHED_FIFO ? EPERM : pthread_create(t, attr, fn, arg);
}

// Every grid point epoch + offset + k T before the task's next release was either run as
// a job or counted as skipped: exact, whatever the load. With SCHED_FIFO the next release
// must also be the first grid point after stop() was called (+-1 for a release that falls
// while stop is being flagged); without it a descheduled thread may stop earlier.
void check_accounting(const Executive& ex, std::size_t task, TimeNs stop_at) {
  const TaskInfo& info = ex.table()[task];
  const TimeNs first = ex.epoch_ns() + info.offset_ns;
  const TimeNs next = ex.next_release(task);
  REQUIRE((next - first) % info.period_ns == 0);
  const auto grid = static_cast<std::uint64_t>((next - first) / info.period_ns);
  const std::uint64_t got = ex.audit(task).jobs() + ex.audit(task).skipped_releases();
  CAPTURE(task, grid, got);
  REQUIRE(got == grid);
  if (ex.rt_status().fifo) {
    const auto want =
        static_cast<std::uint64_t>((stop_at - first + info.period_ns - 1) / info.period_ns);
    REQUIRE(grid + 1 >= want);
    REQUIRE(grid <= want + 1);
  }
}

std::string temp_log(const char* tag) {
  return (std::filesystem::temp_directory_path() /
          ("terrastat_exec_" + std::string(tag) + "_" + std::to_string(getpid()) + ".bin"))
      .string();
}

}  // namespace

TEST_CASE("Executive: SCHED_FIFO refused -> clear error unless allow_non_rt", "[sched][exec]") {
  std::array<Probe, 2> p{};
  ExecutiveConfig cfg;
  cfg.hooks.create_thread = &refuse_fifo;
  cfg.hooks.lock_memory = &no_lock;
  {
    Executive ex;
    REQUIRE(ex.add(spec("a", 5 * kNsPerMs, p[0], 0)) == SchedError::kOk);
    REQUIRE(ex.init(cfg) == SchedError::kRealtimeRefused);
    REQUIRE_FALSE(ex.rt_status().fifo);
    REQUIRE(ex.start() == SchedError::kAlreadyStarted);  // nothing runs after a failed init
  }
  const std::string log = temp_log("nonrt");
  cfg.allow_non_rt = true;
  cfg.audit_log_path = log.c_str();
  cfg.audit_period_ns = 50 * kNsPerMs;
  Executive ex;
  REQUIRE(ex.add(spec("a", 5 * kNsPerMs, p[1], 0)) == SchedError::kOk);
  REQUIRE(ex.init(cfg) == SchedError::kOk);
  REQUIRE_FALSE(ex.rt_status().fifo);
  REQUIRE(ex.rt_status().fifo_errno == EPERM);
  REQUIRE(ex.start() == SchedError::kOk);
  sleep_ms(60);
  ex.stop();
  REQUIRE(p[1].policy.load() == SCHED_OTHER);
  REQUIRE(p[1].jobs.load() > 0);
  AuditLog parsed;
  REQUIRE(read_audit_log(log, parsed).empty());
  REQUIRE(parsed.header.epoch_ns == ex.epoch_ns());
  REQUIRE((parsed.header.flags & kAuditFlagNonRtScheduling) != 0);
  REQUIRE((parsed.header.flags & kAuditFlagMemoryNotLocked) == 0);
  REQUIRE(std::string(parsed.tasks[1].name) == "audit-log");  // the lowest priority
  REQUIRE(parsed.tasks[1].rank == 1);
  std::filesystem::remove(log);
}

TEST_CASE("Executive: mlockall refused -> clear error unless allow_non_rt", "[sched][exec]") {
  Probe p;
  ExecutiveConfig cfg;
  cfg.hooks.lock_memory = &refuse_lock;
  {
    Executive ex;
    REQUIRE(ex.add(spec("a", 5 * kNsPerMs, p, 0)) == SchedError::kOk);
    REQUIRE(ex.init(cfg) == SchedError::kMemoryLockRefused);
  }
  cfg.allow_non_rt = true;
  cfg.hooks.create_thread = &refuse_fifo;  // keep this test independent of privileges
  Executive ex;
  REQUIRE(ex.add(spec("a", 5 * kNsPerMs, p, 0)) == SchedError::kOk);
  REQUIRE(ex.init(cfg) == SchedError::kOk);
  REQUIRE_FALSE(ex.rt_status().memory_locked);
  REQUIRE(ex.rt_status().memory_lock_errno == EPERM);
}

// Three tasks for 400 ms, with the machine's real privileges (allow_non_rt so the test
// also runs where SCHED_FIFO is refused; then the FIFO checks are skipped, loudly).
// One job of the 4 ms task burns 10 ms of CPU: it must be counted as a deadline miss and
// a budget overrun, and at least two releases must be skipped, with later releases still
// on the original grid.
TEST_CASE("Executive: absolute-time releases, RM priorities, overrun counted and skipped",
          "[sched][exec]") {
  std::array<Probe, 3> p{};
  Executive ex;
  REQUIRE(ex.add(spec("slow", 20 * kNsPerMs, p[0], 1 * kNsPerMs)) == SchedError::kOk);
  TaskSpec mid = spec("mid", 4 * kNsPerMs, p[1], 100 * kNsPerUs);
  mid.budget_ns = 2 * kNsPerMs;
  p[1].long_job = 20;
  p[1].long_burn_ns = 10 * kNsPerMs;
  REQUIRE(ex.add(mid) == SchedError::kOk);
  REQUIRE(ex.add(spec("fast", 2 * kNsPerMs, p[2], 50 * kNsPerUs)) == SchedError::kOk);
  ExecutiveConfig cfg;
  cfg.allow_non_rt = true;
  REQUIRE(ex.init(cfg) == SchedError::kOk);
  const TimeNs epoch = Executive::now_ns() + 20 * kNsPerMs;
  for (auto& x : p) {
    x.epoch = epoch;
  }
  REQUIRE(ex.start(epoch) == SchedError::kOk);
  sleep_ms(420);
  const TimeNs stop_at = Executive::now_ns();
  ex.stop();
  if (ex.rt_status().fifo) {
    REQUIRE(p[2].policy.load() == SCHED_FIFO);
    REQUIRE(p[2].priority.load() == 80);
    REQUIRE(p[1].priority.load() == 79);
    REQUIRE(p[0].priority.load() == 78);
  } else {
    WARN("SCHED_FIFO refused on this machine: priority checks skipped");
  }
  for (std::size_t i = 0; i < 3; ++i) {
    CAPTURE(i);
    REQUIRE(p[i].off_grid.load() == 0);
    REQUIRE(ex.sleep_errors(i) == 0);
    REQUIRE(ex.audit(i).jobs() == p[i].jobs.load());
    check_accounting(ex, i, stop_at);
  }
  const TaskAudit& a = ex.audit(1);
  REQUIRE(a.deadline_misses() >= 1);
  REQUIRE(a.budget_overruns() >= 1);
  REQUIRE(a.skipped_releases() >= 2);  // 10 ms of CPU in a 4 ms period
  // Each thread's CPU time, creation to exit: at least what its jobs burned, measured on the
  // same thread clock (so exact whatever the load): "slow" 1 ms a job, "mid" 0.1 ms and one
  // of 10 ms, "fast" 50 us. And it counts what the jobs did, not the wall: "fast" burned
  // 50 us every 2 ms, so under a tenth of the 420 ms it ran (the executive's own work per
  // job is microseconds).
  REQUIRE(ex.thread_cpu_ns(0) >= static_cast<TimeNs>(p[0].jobs.load()) * kNsPerMs);
  REQUIRE(ex.thread_cpu_ns(1) >=
          static_cast<TimeNs>(p[1].jobs.load() - 1) * 100 * kNsPerUs + 10 * kNsPerMs);
  REQUIRE(ex.thread_cpu_ns(2) >= static_cast<TimeNs>(p[2].jobs.load()) * 50 * kNsPerUs);
  REQUIRE(ex.thread_cpu_ns(2) < 42 * kNsPerMs);
}

TEST_CASE("Executive: CPU affinity is applied, and a CPU that does not exist is refused",
          "[sched][exec]") {
  std::array<Probe, 2> p{};
  {
    Executive ex;
    TaskSpec s = spec("pinned", 2 * kNsPerMs, p[0], 10 * kNsPerUs);
    s.cpu = 0;
    REQUIRE(ex.add(s) == SchedError::kOk);
    ExecutiveConfig cfg;
    cfg.allow_non_rt = true;
    REQUIRE(ex.init(cfg) == SchedError::kOk);
    REQUIRE(ex.start() == SchedError::kOk);
    sleep_ms(100);
    ex.stop();
    REQUIRE(p[0].jobs.load() > 0);
    REQUIRE(p[0].cpu_seen.load() == 0);
  }
  Executive ex;
  TaskSpec s = spec("nowhere", 2 * kNsPerMs, p[1], 0);
  s.cpu = CPU_SETSIZE - 1;  // valid index, but no such CPU on any test machine
  REQUIRE(ex.add(s) == SchedError::kOk);
  ExecutiveConfig cfg;
  cfg.allow_non_rt = true;
  REQUIRE(ex.init(cfg) == SchedError::kBadCpu);
  REQUIRE(p[1].jobs.load() == 0);
}

// The zero-heap proof: init allocates; from start() to stop() — several tasks, the audit
// log task writing snapshots, the final snapshot — nothing does.
TEST_CASE("Executive: zero heap allocations after init", "[sched][exec][alloc]") {
  std::array<Probe, 4> p{};
  const std::string log = temp_log("alloc");
  Executive ex;
  REQUIRE(ex.add(spec("t1", 1 * kNsPerMs, p[0], 20 * kNsPerUs)) == SchedError::kOk);
  REQUIRE(ex.add(spec("t2", 3 * kNsPerMs, p[1], 100 * kNsPerUs)) == SchedError::kOk);
  REQUIRE(ex.add(spec("t3", 7 * kNsPerMs, p[2], 300 * kNsPerUs)) == SchedError::kOk);
  REQUIRE(ex.add(spec("t4", 25 * kNsPerMs, p[3], 1 * kNsPerMs)) == SchedError::kOk);
  ExecutiveConfig cfg;
  cfg.allow_non_rt = true;
  cfg.audit_log_path = log.c_str();
  cfg.audit_period_ns = 100 * kNsPerMs;
  REQUIRE(ex.init(cfg) == SchedError::kOk);
  std::uint64_t during = 0;
  TimeNs stop_at = 0;
  {
    const terrastat::test::AllocationScope scope;
    REQUIRE(ex.start() == SchedError::kOk);
    sleep_ms(1500);
    stop_at = Executive::now_ns();
    ex.stop();
    during = scope.count();
  }
  REQUIRE(during == 0);
  for (std::size_t i = 0; i < ex.table().size(); ++i) {
    check_accounting(ex, i, stop_at);
  }
  REQUIRE(ex.audit_log().snapshots() >= 10);
  REQUIRE(ex.audit_log().write_errors() == 0);
  if (!terrastat::test::counts_c_allocations()) {
    WARN("sanitizer build: only operator new is counted, not malloc");
  }
  std::filesystem::remove(log);
}
