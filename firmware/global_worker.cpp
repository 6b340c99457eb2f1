#include "firmware/global_worker.hpp"

#include <algorithm>
#include <span>

#include "sched/cpu_placement.hpp"

namespace terrastat::firmware {
namespace {

// How long the worker sleeps when it found nothing to do. Its rings are sized for far more:
// the cell ring (131 072 hand-overs) holds the whole 300 x 300-cell map recentred at once,
// the CAN line ring (4096) over twenty cost cycles' frames (~150 a cycle at the default
// 500 kbit/s budget). So what bounds the sleep is the CPU its wake-ups cost, not space: at
// 2 ms it woke 500 times a second to find, mostly, nothing (~1 % of a core on the build VM,
// where a wake-up costs ~17 us); at 10 ms it wakes 100 times. A stop still ends the sleep at
// once (wait_until's word).
constexpr TimeNs kIdleSleepNs = 10 * kNsPerMs;

// The worker's whole life: hand-overs and CAN lines drained, checkpoints on wall time.
void worker_entry(void* ctx, sched::WorkerThread& self) noexcept {
  RunState& r = *static_cast<RunState*>(ctx);
  const TimeNs period = r.p->config().global.checkpoint_period_ns;
  TimeNs next_checkpoint = sched::Executive::now_ns() + period;
  while (!self.stop_requested()) {
    if (period > 0 && r.p->global().has_store() && sched::Executive::now_ns() >= next_checkpoint) {
      (void)r.p->global_checkpoint();
      next_checkpoint = sched::Executive::now_ns() + period;
    }
    if (r.p->global_step(8192) + drain_can(r) == 0) {
      (void)self.wait_until(sched::Executive::now_ns() + kIdleSleepNs);
    }
  }
}

}  // namespace

std::size_t drain_can(RunState& r) noexcept {
  if (r.can == nullptr || r.can_log == nullptr) {
    return 0;
  }
  std::size_t n = 0;
  CandumpLine line;
  while (r.can->lines().pop(line)) {  // bounded by the ring's capacity per producer burst
    if (!r.can_log->write(std::as_bytes(std::span<const char>(line.text.data(), line.size)))) {
      ++r.can_log_failures;
    }
    ++n;
  }
  return n;
}

bool start_worker(const RunOptions& o, const sched::Executive& exec, RunState& run,
                  sched::WorkerThread& worker, RunReport& rep) {
  sched::WorkerConfig wc;
  wc.name = "global_maps";
  // Shutdown may find it mid-checkpoint: its bound is the shutdown's second, not 200 ms,
  // or the tasks' stop bound where that is longer (a slow guest starves this SCHED_OTHER
  // thread behind the real-time tasks: 1 s left it behind in a HIL run, exit 1, no maps).
  wc.stop_timeout_ns = std::max(kNsPerS, o.stop_timeout_ns);
  // Away from the real-time tasks' CPUs where the machine has one to spare.
  wc.cpu =
      o.global_worker_cpu >= 0 ? o.global_worker_cpu : sched::pick_non_rt_cpu(exec.table().tasks());
  if (worker.start(wc, worker_entry, &run) != sched::SchedError::kOk) {
    rep.error = "cannot start the global-map worker";
    return false;
  }
  return true;
}

}  // namespace terrastat::firmware
