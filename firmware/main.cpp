// terrastatd: the terrain and traversability executive. See docs/firmware.md.
//   terrastatd --config FILE                      (live: Velodyne UDP, INS serial)
//   terrastatd --replay PCAP --ins FILE [--config FILE] [--virtual-clock] [--out DIR]
//   terrastatd --config FILE --check-config | --print-config
//   terrastatd --version
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "config/config.hpp"
#include "firmware/outputs.hpp"
#include "firmware/replay_run.hpp"
#include "firmware/sd_notify.hpp"
#include "firmware/signals.hpp"
#include "firmware/task_set.hpp"
#include "test/support/alloc_counter.hpp"  // the counting allocator linked into terrastatd

#ifndef TERRASTAT_VERSION
#define TERRASTAT_VERSION "unknown"
#endif

namespace {

struct Cli {
  std::string config;
  std::string pcap;
  std::string ins;
  std::string out = "out";
  std::string summary;
  bool virtual_clock = false;
  bool check = false;
  bool print = false;
  bool version = false;
  bool help = false;
  bool allow_non_rt = false;
  bool progress = true;
  bool resume = false;
  double stop_after_s = 0.0;
  // Fault injection for the bench (docs/hil.md): map job number JOB busy-runs S seconds.
  std::uint64_t stall_map_job = 0;
  double stall_map_s = 0.0;
};

constexpr const char* kUsage =
    "usage: terrastatd --config FILE [--out DIR] [--summary FILE] [--allow-non-rt]\n"
    "       terrastatd --replay PCAP --ins FILE [--config FILE] [--virtual-clock] [--out DIR]\n"
    "                  [--summary FILE] [--allow-non-rt] [--stop-after S] [--no-progress]\n"
    "                  [--resume] [--inject-map-stall JOB:S]\n"
    "       terrastatd --config FILE (--check-config | --print-config)\n"
    "       terrastatd --version\n"
    "Runs the terrain and traversability pipeline on the executive. Live (--config alone) it\n"
    "reads the Velodyne UDP receiver ([lidar] address, data_port, position_port) and the INS\n"
    "serial port ([ins] device, baud) until SIGTERM. A replay feeds a\n"
    "Velodyne capture and a NovAtel stream at 1x on real-time threads, or on the virtual\n"
    "clock (deterministic, as fast as the CPU allows). The global maps are tiled, with cold\n"
    "tiles and periodic checkpoints in DIR/maps (--resume continues its checkpoint where\n"
    "there is one, else starts fresh; without it a folder holding one is refused); at the\n"
    "end it writes DIR/terrain.tstat,\n"
    "DIR/traversability.tstat, the audit log and the summary. SIGTERM/SIGINT stop it cleanly.\n";

// The options, as tables: those taking a string and where it goes, and the switches with the
// value each sets. --stop-after, the one number, is parsed on its own.
struct StringOption {
  std::string_view name;
  std::string Cli::*field;
};
constexpr std::array kStringOptions{
    StringOption{"--config", &Cli::config},   StringOption{"--replay", &Cli::pcap},
    StringOption{"--ins", &Cli::ins},         StringOption{"--out", &Cli::out},
    StringOption{"--summary", &Cli::summary},
};
struct Switch {
  std::string_view name;
  bool Cli::*field;
  bool value;
};
constexpr std::array kSwitches{
    Switch{"--virtual-clock", &Cli::virtual_clock, true},
    Switch{"--check-config", &Cli::check, true},
    Switch{"--print-config", &Cli::print, true},
    Switch{"--version", &Cli::version, true},
    Switch{"--allow-non-rt", &Cli::allow_non_rt, true},
    Switch{"--no-progress", &Cli::progress, false},
    Switch{"--resume", &Cli::resume, true},
    Switch{"--help", &Cli::help, true},
    Switch{"-h", &Cli::help, true},
};

// --inject-map-stall JOB:S (fault injection on the bench: map job JOB runs S seconds).
bool parse_stall(const char* text, Cli& c) {
  char* end = nullptr;
  const unsigned long long job = std::strtoull(text, &end, 10);
  if (end == text || *end != ':') {
    std::fprintf(stderr, "terrastatd: --inject-map-stall needs JOB:SECONDS\n");
    return false;
  }
  const char* s = end + 1;
  c.stall_map_s = std::strtod(s, &end);
  if (end == s || *end != '\0' || job == 0 || !(c.stall_map_s > 0.0 && c.stall_map_s <= 60.0)) {
    std::fprintf(stderr, "terrastatd: --inject-map-stall needs JOB >= 1 and 0 < S <= 60\n");
    return false;
  }
  c.stall_map_job = job;
  return true;
}

bool parse_stop_after(const char* text, Cli& c) {
  char* end = nullptr;
  c.stop_after_s = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(c.stop_after_s > 0.0)) {
    std::fprintf(stderr, "terrastatd: --stop-after needs seconds > 0\n");
    return false;
  }
  return true;
}

// False with a message on a bad command line.
bool parse(int argc, char** argv, Cli& c) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const auto sw = std::find_if(kSwitches.begin(), kSwitches.end(),
                                 [&](const Switch& s) { return s.name == a; });
    if (sw != kSwitches.end()) {
      c.*(sw->field) = sw->value;
      continue;
    }
    const auto so = std::find_if(kStringOptions.begin(), kStringOptions.end(),
                                 [&](const StringOption& s) { return s.name == a; });
    const bool stop_after = a == "--stop-after";
    const bool stall = a == "--inject-map-stall";
    if (so == kStringOptions.end() && !stop_after && !stall) {
      std::fprintf(stderr, "terrastatd: unknown option %s\n%s", argv[i], kUsage);
      return false;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "terrastatd: %s needs a value\n", argv[i]);
      return false;
    }
    const char* value = argv[++i];
    if (stop_after || stall) {
      if (!(stop_after ? parse_stop_after(value, c) : parse_stall(value, c))) {
        return false;
      }
    } else {
      c.*(so->field) = value;
    }
  }
  return true;
}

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

// The replay's options from the configuration and the command line.
terrastat::firmware::ReplayRunOptions replay_options(const Cli& cli,
                                                     const terrastat::config::Config& cfg,
                                                     const terrastat::firmware::SignalWatch& sig) {
  using terrastat::TimeNs;
  const auto& fw = cfg.firmware;
  terrastat::firmware::ReplayRunOptions o;
  o.pcap_path = cli.pcap;
  o.ins_path = cli.ins;
  o.virtual_clock = cli.virtual_clock;
  o.live = cli.pcap.empty();  // --config alone: the Velodyne UDP receiver and the INS serial
  o.live_input = fw.live;
  o.allow_non_rt = cli.allow_non_rt || fw.executive.allow_non_rt;
  o.top_priority = fw.executive.top_priority;
  o.stop_timeout_ns = static_cast<TimeNs>(std::llround(fw.executive.stop_timeout_s * 1e9));
  o.pipeline = fw.pipeline;
  o.lidar_calibration = fw.lidar_calibration_table;  // [lidar] calibration; none: built-in
  o.tasks = terrastat::firmware::task_params(fw.tasks);
  o.watermark_lag_ns = static_cast<TimeNs>(fw.executive.watermark_lag_s * 1e9);
  o.max_replay_bytes = static_cast<std::size_t>(fw.replay_max_bytes);
  o.global_worker_cpu = fw.executive.global_worker_cpu;
  o.stop_after_ns = static_cast<TimeNs>(cli.stop_after_s * 1e9);
  o.progress = cli.progress && !o.live;  // live has no end to count towards
  o.map_dir = cli.out + "/maps";         // hal::FileTileStore: tiles, manifests, its lock
  o.resume = cli.resume;
  o.stop_request = &sig.stop_requested();
  o.allocation_count = count_allocations;
  o.watchdog_max_misses = fw.executive.watchdog_max_misses;
  if (cfg.can_output.protocol.enabled) {
    o.can = cfg.can_output.protocol;
    if (o.live && cfg.can_output.live_socket) {
      // Live: the cost cells on the vehicle bus (SocketCAN [can_output] interface).
      o.can_socket = true;
      o.can_section = cfg.can_output;
    } else {
      // A replay: the cost cells as the bus would carry them, logged in candump format.
      o.can_log_path = cli.out + "/cost.candump";
    }
  }
  o.gpio = fw.gpio;
  o.stall_map_job = cli.stall_map_job;
  o.stall_map_ns = static_cast<TimeNs>(cli.stall_map_s * 1e9);
  if (!cli.virtual_clock && fw.executive.audit_log) {
    o.audit_log_dir = cli.out;  // per boot: audit-NNNNNN.tslog, never truncating the last
  }
  return o;
}

// The replay itself, its final checkpoint and summary. Exit status.
int run(const Cli& cli, const terrastat::config::Config& cfg,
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
  firmware::ReplayRunOptions o = replay_options(cli, cfg, signals);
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
  firmware::ReplayRunReport rep = firmware::run_replay(o);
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
  // The final tiled checkpoint was written by run_replay; now the single-file maps (dense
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
  Cli cli;
  if (!parse(argc, argv, cli)) {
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
    std::printf("terrastatd: %s: configuration valid\n", cli.config.c_str());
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
  return run(cli, cfg, signals);
}
