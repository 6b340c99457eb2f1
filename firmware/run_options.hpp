#pragma once
// The run's options (RunOptions, daemon_run.hpp) from the validated configuration and
// the command line: the executive, tasks, pipeline, live inputs, GPIO roles and watchdog
// from [executive], [tasks.*] and the rest; the input files, the output folder (OUT/maps,
// OUT/cost.candump, the audit logs in OUT), the flags and the fault injection from the
// command line; the stop flag from the signal watch (which must outlive the run).
// Left to the caller: the systemd notifier and the allocation counter (the binary's own).
//
// Start-up, main thread; allocates (strings, the configuration's copies).
#include "config/config.hpp"
#include "firmware/command_line.hpp"
#include "firmware/daemon_run.hpp"
#include "firmware/signals.hpp"

namespace terrastat::firmware {

RunOptions run_options(const CommandLine& cli, const config::Config& cfg, const SignalWatch& sig);

}  // namespace terrastat::firmware
