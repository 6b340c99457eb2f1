// terrastatd: the terrain and traversability executive. See docs/firmware.md.
//   terrastatd --config FILE                      (live: Velodyne UDP, INS serial)
//   terrastatd --replay PCAP --ins FILE [--config FILE] [--virtual-clock] [--out DIR]
//   terrastatd --config FILE --check-config | --print-config
//   terrastatd --version
// main() holds the order (signals, command line, configuration, the run) and the exit
// codes; the command line is command_line.hpp, the run's options run_options.hpp.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>
#include <string_view>

#include "config/config.hpp"
#include "firmware/command_line.hpp"
#include "firmware/daemon_run.hpp"
#include "firmware/outputs.hpp"
#include "firmware/pipeline_setup.hpp"
#include "firmware/run_options.hpp"
#include "firmware/sd_notify.hpp"
#include "firmware/signals.hpp"
#include "pipeline/memory_plan.hpp"
#include "sched/available_memory.hpp"
#include "test/support/alloc_counter.hpp"  // the counting allocator linked into terrastatd

#ifndef TERRASTAT_VERSION
#define TERRASTAT_VERSION "unknown"
#endif

namespace {

using terrastat::firmware::CommandLine;
using terrastat::firmware::kUsage;

std::uint64_t count_allocations() noexcept { return terrastat::test::allocation_count(); }

// OpenBLAS starts its thread pool when it is loaded, before main(), unless told not to:
// re-execute once with OPENBLAS_NUM_THREADS=1 so that no BLAS thread ever competes with the
// real-time tasks (warm_up() also sets one thread for the calls themselves).
void single_threaded_blas(char** argv) {
  const char* n = std::getenv("OPENBLAS_NUM_THREADS");
  if (n != nullptr && std::string_view(n) == "1") {
    return;
  }
  if (setenv("OPENBLAS_NUM_THREADS", "1", 1) == 0) {
    execv("/proc/self/exe", argv);  // returns only on failure: carry on, warm_up still limits it
  }
}

// --check-config on a valid file: that, and the memory plan and whether it fits here, locked
// as a vehicle run locks it (the file may be checked on another machine than the one it is
// for, so a plan too large for this one is not an error).
void say_valid(const CommandLine& cli, const terrastat::config::Config& cfg) {
  namespace pipeline = terrastat::pipeline;
  const pipeline::PipelineMemory plan = pipeline::pipeline_memory(cfg.firmware.pipeline);
  const std::uint64_t have =
      terrastat::sched::available_memory_bytes(terrastat::sched::MemoryUse::kLocked);
  std::printf("terrastatd: %s: configuration valid; the pipeline needs %s%s\n", cli.config.c_str(),
              terrastat::firmware::memory_plan_line(plan).c_str(),
              plan.total() <= have ? "" : " (more than this machine has available now)");
}

// run_daemon, with a std::bad_alloc as a failed start. The pipeline's own allocation is
// planned and checked (open_pipeline), and nothing allocates on the task paths after init
// complete, so this is the start-up's other allocations (the replay's inputs, loaded whole;
// the devices' buffers), before any task ran.
terrastat::firmware::RunReport run_guarded(const terrastat::firmware::RunOptions& o) {
  try {
    return terrastat::firmware::run_daemon(o);
  } catch (const std::bad_alloc&) {
    terrastat::firmware::RunReport rep;
    rep.error =
        "out of memory while starting (outside the planned pipeline: the replay's inputs or "
        "the devices' buffers)";
    return rep;
  }
}

// The replay itself, its final checkpoint and summary. Exit status.
int run(const CommandLine& cli, const terrastat::config::Config& cfg,
        terrastat::firmware::SignalWatch& signals) {
  namespace firmware = terrastat::firmware;
  std::string err;
  if (!signals.start(&err)) {
    std::fprintf(stderr, "terrastatd: %s\n", err.c_str());
    return 1;
  }
  std::error_code ec;
  const bool created = std::filesystem::create_directories(cli.out, ec);
  if (ec) {
    std::fprintf(stderr, "terrastatd: cannot create %s: %s\n", cli.out.c_str(),
                 ec.message().c_str());
    return 1;
  }
  firmware::RunOptions o = firmware::run_options(cli, cfg, signals);
  o.allocation_count = count_allocations;
  // systemd (Type=notify): the socket and address prepared now; off without NOTIFY_SOCKET.
  firmware::SdNotifier notifier;
  if (const std::string warn = notifier.open_from_environment(); !warn.empty()) {
    std::fprintf(stderr, "terrastatd: warning: %s\n", warn.c_str());
  }
  if (cli.virtual_clock && notifier.watchdog_interval_ns() > 0) {
    std::fprintf(stderr,
                 "terrastatd: warning: WATCHDOG_USEC is set, but on the virtual clock no "
                 "monitor runs in real time: no watchdog pings will be sent\n");
  }
  o.notify = &notifier;
  // A failed start (a device missing, a config the hardware refuses) leaves nothing behind:
  // a folder this run created holds only what this run put there (the map folder's lock,
  // perhaps a first checkpoint), so it goes whole; an existing one keeps its contents.
  const bool maps_created = !std::filesystem::exists(o.map_dir, ec);
  firmware::RunReport rep = run_guarded(o);
  if (!rep.error.empty()) {
    std::fprintf(stderr, "terrastatd: %s\n", rep.error.c_str());
    rep = {};  // the map folder's store (its lock and descriptors) closed first
    if (created) {
      std::filesystem::remove_all(cli.out, ec);
    } else if (maps_created) {
      std::filesystem::remove_all(o.map_dir, ec);
    }
    return 1;
  }
  // The final tiled checkpoint was written by run_daemon; now the single-file maps (dense
  // windows over the known tiles), then the summary.
  err = firmware::save_maps(*rep.pipeline, cli.out);
  if (err.empty()) {
    err = firmware::write_summary(rep, o,
                                  cli.summary.empty() ? cli.out + "/summary.txt" : cli.summary);
  }
  if (!err.empty()) {
    std::fprintf(stderr, "terrastatd: %s\n", err.c_str());
    return 1;
  }
  std::printf(
      "terrastatd: wrote %s/maps (checkpoint), %s/terrain.tstat, %s/traversability.tstat%s%s\n",
      cli.out.c_str(), cli.out.c_str(), cli.out.c_str(), rep.audit_log_file.empty() ? "" : ", ",
      rep.audit_log_file.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace terrastat;
  single_threaded_blas(argv);
  // 1. Signals blocked before any thread exists; a signalfd receives them.
  firmware::SignalWatch signals;
  std::string err;
  if (!signals.block(&err)) {
    std::fprintf(stderr, "terrastatd: %s\n", err.c_str());
    return 1;
  }
  CommandLine cli;
  if (!firmware::parse_command_line(argc, argv, cli)) {
    return 2;
  }
  if (cli.help || cli.version) {
    std::printf(cli.help ? "%s" : "terrastatd %s\n", cli.help ? kUsage : TERRASTAT_VERSION);
    return 0;
  }
  // 2. The whole configuration, validated.
  config::Config cfg;
  if (!cli.config.empty()) {
    auto loaded = config::load_file(cli.config);
    if (!loaded.error.empty()) {
      std::fprintf(stderr, "terrastatd: %s\n", loaded.error.c_str());
      return 2;
    }
    cfg = std::move(loaded.config);
  } else if (cli.check || cli.print) {
    std::fprintf(stderr, "terrastatd: --check-config and --print-config need --config FILE\n");
    return 2;
  }
  if (cli.check) {
    say_valid(cli, cfg);
    return 0;
  }
  if (cli.print) {
    std::fputs(config::describe(cfg.firmware).c_str(), stdout);
    return 0;
  }
  if (cli.pcap.empty() != cli.ins.empty()) {
    std::fprintf(stderr, "terrastatd: --replay and --ins go together\n%s", kUsage);
    return 2;
  }
  if (cli.pcap.empty() && (cli.config.empty() || cli.virtual_clock)) {
    std::fprintf(stderr, "terrastatd: live input needs --config FILE (and no --virtual-clock)\n");
    return 2;
  }
  // The last resort, after the run (the start's are caught in run(), which removes what it
  // created): the single-file maps and the summary, once the checkpoint is written. A clear
  // error and exit 1, not std::terminate's abort and core dump.
  try {
    return run(cli, cfg, signals);
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "terrastatd: out of memory (outside the planned pipeline)\n");
    return 1;
  }
}
