#pragma once
// A run on the threaded executive (sched::Executive: one SCHED_FIFO thread per task, memory
// locked, or loudly not real-time with allow_non_rt), at 1× on CLOCK_MONOTONIC, with the
// global-map worker beside it (global_worker.hpp). Order: tasks added, executive
// initialised (threads parked), worker started, the clock mapping set (a replay: the
// first datum at the epoch; live: the host's CLOCK_REALTIME until the INS mapping
// exists), "init complete", READY=1 and the watchdog gate armed, start on a boundary of
// the longest period. Shutdown: the shutdown flag (release), STOPPING=1, one cost period's
// grace so the output goes invalid on the bus, the executive stopped (bounded), the worker
// stopped, the monitor's and the audit's figures into rep.
//
// Main thread; blocks for the run, polling every 50 ms for the end of the data or a stop
// request. No allocation after "init complete" (counted into rep). Errors in rep.error.
#include "firmware/daemon_run.hpp"
#include "firmware/run_state.hpp"

namespace terrastat::firmware {

void run_threaded(const RunOptions& o, RunState& run, const DataSpan& span, RunReport& rep);

}  // namespace terrastat::firmware
