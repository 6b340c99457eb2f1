#pragma once
// The non-real-time side of a run: the global-map worker (threaded executive) and the CAN
// log's drain, which the worker and, on the virtual clock, the main loop between slices
// both use.
//
// The worker (sched::WorkerThread: SCHED_OTHER, named `global_maps`, signals blocked,
// pinned away from the real-time CPUs when asked) drains the pipeline's hand-over rings into
// the global maps and the cost task's candump lines into the log file, then sleeps until the
// next 10 ms (kIdleSleepNs) or a stop. Every global.checkpoint_period_ns of wall time it
// checkpoints both global maps (this thread only; a failure is counted and the previous checkpoint
// stays loadable). It may block on file I/O: it is the thread that may.
#include <cstddef>

#include "firmware/daemon_run.hpp"
#include "firmware/run_state.hpp"
#include "sched/executive.hpp"
#include "sched/worker_thread.hpp"

namespace terrastat::firmware {

// The cost task's candump lines into run.can_log (nothing without a CAN log); how many.
// Bounded by the line ring's capacity per producer burst; a failed write is counted in
// run.can_log_failures. The ring's one consumer: the worker, or the main loop when none runs.
std::size_t drain_can(RunState& run) noexcept;

// Starts the worker on `run` (which must outlive it), off the executive's real-time CPUs
// unless o.global_worker_cpu says where. Its stop bound: the longer of 1 s and the tasks'
// stop timeout. Start-up, main thread. False with rep.error set.
bool start_worker(const RunOptions& o, const sched::Executive& exec, RunState& run,
                  sched::WorkerThread& worker, RunReport& rep);

}  // namespace terrastat::firmware
