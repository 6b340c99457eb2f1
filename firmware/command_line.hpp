#pragma once
// terrastatd's command line: the options as tables (those taking a string and where it
// goes, the switches with the value each sets; --stop-after and --inject-map-stall parsed
// on their own) into CommandLine, and the usage text (--help; tools/scripts/check-docs.sh
// checks the docs' terrastatd lines against it). Which combinations make sense is main's
// to judge, after the configuration is loaded.
//
// Start-up, main thread; a bad command line is said on stderr.
#include <cstdint>
#include <string>

namespace terrastat::firmware {

struct CommandLine {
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

inline constexpr const char* kUsage =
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

// argv[1..argc) into c. False with a message on stderr on a bad command line (an unknown
// option, a missing or bad value).
bool parse_command_line(int argc, char** argv, CommandLine& c);

}  // namespace terrastat::firmware
