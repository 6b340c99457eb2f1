// The non-real-time worker: its thread's properties (read back independently from the
// kernel), delivery of every notified item, the timed wait, a bounded stop with a worker
// that will not stop, and no heap use on the notify path.
#include <catch2/catch.hpp>

#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <memory>
#include <string>

#include "sched/lockfree/spsc_ring.hpp"
#include "sched/os_wait.hpp"
#include "sched/worker_thread.hpp"
#include "test/support/alloc_counter.hpp"

using namespace terrastat::sched;
using terrastat::kNsPerMs;
using terrastat::TimeNs;

namespace {

struct Rig {
  SpscRing<std::uint32_t, 1024> ring;
  std::atomic<std::uint64_t> sum{0};
  std::atomic<std::uint64_t> items{0};
  std::atomic<int> policy{-1};
  std::atomic<int> blocked{-1};
  std::atomic<int> cpu{-2};
  std::atomic<long> tid{0};
  std::atomic<bool> ignore_stop{false};
  std::atomic<bool> let_go{false};
  std::atomic<TimeNs> timed_wait_ns{0};
  std::atomic<bool> ready{false};  // the timed wait is done: the producer may start

  static void body(void* ctx, WorkerThread& self) noexcept {
    auto* r = static_cast<Rig*>(ctx);
    int policy = 0;
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    r->policy.store(policy);
    sigset_t mask;
    pthread_sigmask(SIG_BLOCK, nullptr, &mask);
    r->blocked.store(sigismember(&mask, SIGTERM) == 1 && sigismember(&mask, SIGHUP) == 1 ? 1 : 0);
    r->cpu.store(sched_getcpu());
    r->tid.store(static_cast<long>(::syscall(SYS_gettid)));
    // A timed wait with nothing notified: returns at its deadline, not before.
    const TimeNs t0 = monotonic_now_ns();
    self.wait_until(t0 + 20 * kNsPerMs);
    r->timed_wait_ns.store(monotonic_now_ns() - t0);
    r->ready.store(true);
    for (;;) {
      std::uint32_t v = 0;
      while (r->ring.pop(v)) {
        r->sum.fetch_add(v);
        r->items.fetch_add(1);
      }
      if (r->ignore_stop.load()) {
        // A worker stuck in a call that does not return (bounded for safety: 10 s).
        for (int k = 0; k < 10'000 && !r->let_go.load(); ++k) {
          const timespec nap{0, 1'000'000};
          nanosleep(&nap, nullptr);
        }
        return;
      }
      if (!self.wait_until(monotonic_now_ns() + 1'000 * kNsPerMs)) {
        return;
      }
    }
  }
};

}  // namespace

TEST_CASE("WorkerThread: SCHED_OTHER, named, signals blocked, pinned; delivers everything",
          "[sched][worker]") {
  auto rig = std::make_unique<Rig>();
  auto w = std::make_unique<WorkerThread>();
  REQUIRE(w->start({.name = "global-map-worker", .cpu = 0}, &Rig::body, rig.get()) ==
          SchedError::kOk);
  REQUIRE(w->start({.name = "again"}, &Rig::body, rig.get()) == SchedError::kAlreadyStarted);
  // Producer: 20'000 items in bursts, notifying after each burst, as a real-time task
  // would after pushing hand-overs. The notify path allocates nothing.
  for (int k = 0; k < 2000 && !rig->ready.load(); ++k) {
    const timespec nap{0, 1'000'000};
    nanosleep(&nap, nullptr);
  }
  REQUIRE(rig->ready.load());
  std::uint64_t want = 0;
  std::uint64_t allocations = 0;
  {
    const terrastat::test::AllocationScope scope;
    for (std::uint32_t burst = 0; burst < 200; ++burst) {
      for (std::uint32_t k = 0; k < 100; ++k) {
        const std::uint32_t v = burst * 100 + k;
        while (!rig->ring.push(v)) {
          w->notify();
          sched_yield();
        }
        want += v;
      }
      w->notify();
    }
    allocations = scope.count();
  }
  REQUIRE(allocations == 0);
  for (int k = 0; k < 2000 && rig->items.load() < 20'000; ++k) {
    const timespec nap{0, 1'000'000};
    nanosleep(&nap, nullptr);
  }
  REQUIRE(rig->items.load() == 20'000);
  REQUIRE(rig->sum.load() == want);
  // The kernel's view of the thread, read from /proc: its name.
  std::ifstream comm("/proc/self/task/" + std::to_string(rig->tid.load()) + "/comm");
  std::string name;
  std::getline(comm, name);
  REQUIRE(name == "global-map-work");  // 15 bytes
  REQUIRE(rig->policy.load() == SCHED_OTHER);
  REQUIRE(rig->blocked.load() == 1);
  REQUIRE(rig->cpu.load() == 0);
  REQUIRE(rig->timed_wait_ns.load() >= 20 * kNsPerMs);
  REQUIRE(w->notifications() >= 200);
  REQUIRE(w->thread_cpu_ns() == 0);  // still running: not yet known
  const TimeNs t0 = monotonic_now_ns();
  REQUIRE(w->stop());  // the worker sleeps up to 1 s per wait: stop must wake it
  REQUIRE(monotonic_now_ns() - t0 < 100 * kNsPerMs);
  REQUIRE_FALSE(w->running());
  // Its CPU time once it exited: some (it summed 20 000 items), and far below the wall time
  // it lived through (most of it asleep in the timed wait and between bursts).
  REQUIRE(w->thread_cpu_ns() > 0);
  REQUIRE(w->thread_cpu_ns() < rig->timed_wait_ns.load());
}

TEST_CASE("WorkerThread: stop() is bounded when the worker will not stop", "[sched][worker]") {
  auto rig = std::make_unique<Rig>();
  rig->ignore_stop.store(true);
  auto w = std::make_unique<WorkerThread>();
  REQUIRE(w->start({.name = "stuck", .stop_timeout_ns = 80 * kNsPerMs}, &Rig::body, rig.get()) ==
          SchedError::kOk);
  const TimeNs t0 = monotonic_now_ns();
  REQUIRE_FALSE(w->stop());
  const TimeNs took = monotonic_now_ns() - t0;
  REQUIRE(took >= 80 * kNsPerMs);
  REQUIRE(took < 80 * kNsPerMs + 50 * kNsPerMs);  // 50 ms: this shared machine's slack
  REQUIRE(w->abandoned());
  REQUIRE_FALSE(w->stop());  // idempotent, and still bounded (returns at once)
  rig->let_go.store(true);
  w.reset();  // joins the left-behind thread now that it returns
}

TEST_CASE("WorkerThread: bad configurations are refused", "[sched][worker]") {
  Rig rig;
  WorkerThread a;
  REQUIRE(a.start({.name = ""}, &Rig::body, &rig) == SchedError::kBadName);
  REQUIRE(a.start({.name = "x"}, nullptr, &rig) == SchedError::kNoEntry);
  REQUIRE(a.start({.name = "x", .cpu = -5}, &Rig::body, &rig) == SchedError::kBadCpu);
  REQUIRE(a.start({.name = "x", .cpu = CPU_SETSIZE - 1}, &Rig::body, &rig) ==
          SchedError::kBadCpu);  // a valid index no machine here has
  REQUIRE_FALSE(a.running());
}
