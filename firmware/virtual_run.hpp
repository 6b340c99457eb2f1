#pragma once
// A run on the virtual clock (sched::VirtualExecutive): one thread, simulated time starting
// at 0 = the first datum, each job costing its task's modelled_cost_ns, so the same inputs
// give the same maps, snapshots, CAN log and summary counts every time, as fast as the CPU
// allows. Between 100 ms slices the main thread drains the hand-over rings into the global
// maps, checkpoints on the simulated clock and drains the CAN log; no monitor runs in real
// time, so systemd gets READY=1 and STOPPING=1 but never a watchdog ping.
//
// Main thread; blocks for the run (until span.end_gps on the data's clock or a stop
// request). No allocation after "init complete" (counted into rep). Errors in rep.error.
#include "firmware/daemon_run.hpp"
#include "firmware/run_state.hpp"

namespace terrastat::firmware {

void run_virtual(const RunOptions& o, RunState& run, const DataSpan& span, RunReport& rep);

}  // namespace terrastat::firmware
