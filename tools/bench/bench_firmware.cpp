// The whole pipeline's cost (issue 10): CPU per second of VLP-16 input and of a real
// (simulated) HDL-64E S3 dual-return stream (2.2 M returns/s on the wire), per-task WCET and
// p99 on the threaded executive, RSS, the scan -> published-snapshot latency, and
// instructions per lidar return (callgrind). Targets: HDL-64E dual at <= 10 % of one core;
// latency p99 <= 15 ms.
//
// Input: simulated drives in wire formats (tools/sim/wire_writer), generated here: a VLP-16
// one, and two HDL-64E dual-return ones (hal/velodyne's encoder: upper/lower blocks, 5787
// packets/s, the simulated unit's calibration, KITTI-like mount 1.73 m): "edges", where a
// firing has a second echo only when its footprint reaches a surface over 1 m farther (past
// an edge: few), and "every echo", where any farther second echo counts (on the ground
// nearly every firing: the most points the stream can carry, the worst case for the map).
//   offline     the pipeline's step functions on one thread, as `terrastat replay --pcap`
//               runs them (10 ms map ticks on the data clock), thread CPU time per stage,
//               best of three; HDL-64E as 10 sectors per revolution (the shipped
//               configuration) and as whole revolutions, and with the paper's detector
//               instead of the default fine-step one (what the latter costs).
//   threaded    terrastatd's replay at 1x on the executive: per-task WCET, p99, misses,
//               latency (the data clock: last return of a scan -> end of the map job
//               that published it, which includes waiting for the INS pose after it), for
//               the VLP-16 and the HDL-64E "every echo" drive.
//   busy CPUs   (--busy-cpus) the threaded runs again with a SCHED_IDLE spinner on every CPU
//               (busy_cpus.hpp): what the machine's idle state adds to the threads' CPU.
//   callgrind   re-runs itself under valgrind's callgrind with collection on only around
//               the offline loop: instructions per return (stable on a noisy machine and
//               what carries over to the ECU's cores, modulo ISA), both sensors.
#include <time.h>
#include <unistd.h>
#include <valgrind/callgrind.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "config/config.hpp"
#include "firmware/warm_up.hpp"
#include "hal/ins/attitude.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/encoder.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "pipeline/stages.hpp"
#include "tools/bench/busy_cpus.hpp"
#include "tools/bench/drive_input.hpp"
#include "tools/bench/threaded_figures.hpp"
#include "tools/sim/wire_writer.hpp"

using namespace terrastat;
using terrastat::bench::generate;
using terrastat::bench::hdl64e_drive;
using terrastat::bench::Input;
using terrastat::bench::kHdl64eMountM;
using terrastat::bench::lidar_seconds;
using terrastat::bench::load_or_say;
using terrastat::bench::Paths;
using terrastat::bench::vlp16_drive;

namespace {

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct StageCpu {
  double lidar = 0, ins = 0, map = 0, global = 0;
  std::uint64_t wire_returns = 0;  // return slots in the data packets (384 per packet)
  std::uint64_t returns = 0;
  std::uint64_t scans = 0;
  double data_s = 0;
  [[nodiscard]] double total() const { return lidar + ins + map + global; }
};

// The offline loop: terrastat replay's order (lidar and INS up to the tick, one map job,
// one global drain), thread CPU per stage.

StageCpu offline(const Input& in, const pipeline::PipelineConfig& cfg,
                 const hal::velodyne::Calibration& cal, bool callgrind) {
  auto p = std::make_unique<pipeline::Pipeline>(cfg, cal);
  const int leap = cfg.lidar.leap_seconds;
  const auto gps_of = [leap](TimeNs utc) {
    return pipeline::gps_from_realtime(pipeline::RealtimeNs{utc}, leap).ns;
  };
  const TimeNs t0 = std::min(gps_of(in.lidar.front().capture_utc_ns), in.ins.front().t_gps_ns);
  const TimeNs t1 = std::max(gps_of(in.lidar.back().capture_utc_ns), in.ins.back().t_gps_ns);
  const TimeNs tick = 10 * kNsPerMs;
  std::size_t li = 0;
  std::size_t ii = 0;
  StageCpu s;
  if (callgrind) {
    CALLGRIND_TOGGLE_COLLECT;
  }
  for (TimeNs t = t0 - t0 % tick; t <= t1 + tick; t += tick) {
    double c = cpu_s();
    for (; li < in.lidar.size() && gps_of(in.lidar[li].capture_utc_ns) <= t; ++li) {
      p->lidar_datagram(in.lidar[li].bytes, pipeline::RealtimeNs{in.lidar[li].capture_utc_ns});
    }
    double c2 = cpu_s();
    s.lidar += c2 - c;
    for (; ii < in.ins.size() && in.ins[ii].t_gps_ns <= t; ++ii) {
      p->ins_bytes(in.ins[ii].bytes);
    }
    c = cpu_s();
    s.ins += c - c2;
    (void)p->map_job(pipeline::GpsNs{t - 2 * kNsPerMs}, pipeline::MonoNs{t});
    c2 = cpu_s();
    s.map += c2 - c;
    (void)p->global_step(pipeline::kCellRingCapacity);
    s.global += cpu_s() - c2;
  }
  if (callgrind) {
    CALLGRIND_TOGGLE_COLLECT;
  }
  s.returns = p->map().counters().ingest.total();
  s.wire_returns = p->lidar().counters().data_packets * hal::velodyne::kMaxPointsPerPacket;
  s.scans = p->map().counters().scans_ingested;
  s.data_s = lidar_seconds(in);
  return s;
}

void print_stage(const char* tag, const StageCpu& s) {
  const double rate = static_cast<double>(s.returns) / s.data_s;
  std::printf("%s_wire_returns_per_s: %.0f returns/s\n", tag,
              static_cast<double>(s.wire_returns) / s.data_s);
  std::printf("%s_returns_per_s: %.0f points/s\n", tag, rate);
  std::printf("%s_scans_per_s: %.0f scans/s\n", tag, static_cast<double>(s.scans) / s.data_s);
  std::printf("%s_cpu_total: %.2f %% of one core\n", tag, 100.0 * s.total() / s.data_s);
  std::printf("%s_cpu_lidar: %.2f %% of one core\n", tag, 100.0 * s.lidar / s.data_s);
  std::printf("%s_cpu_ins: %.2f %% of one core\n", tag, 100.0 * s.ins / s.data_s);
  std::printf("%s_cpu_map: %.2f %% of one core\n", tag, 100.0 * s.map / s.data_s);
  std::printf("%s_cpu_global: %.2f %% of one core\n", tag, 100.0 * s.global / s.data_s);
  std::printf("%s_ns_per_return: %.1f ns\n", tag, 1e9 * s.total() / static_cast<double>(s.returns));
}

}  // namespace

namespace {

StageCpu best_of_three(const Input& in, const pipeline::PipelineConfig& cfg,
                       const hal::velodyne::Calibration& cal) {
  StageCpu best;
  for (int rep = 0; rep < 3; ++rep) {  // the machine is shared: the least disturbed run
    const StageCpu s = offline(in, cfg, cal, false);
    if (rep == 0 || s.total() < best.total()) {
      best = s;
    }
  }
  return best;
}

// The shipped configuration for an HDL-64E S3 in dual return: the simulated unit's
// calibration, its mount, scan buffers for its returns (a 10th of a revolution holds up
// to 22 k; a whole one 222 k) as many as the start-up check asks (pipeline/scan_buffers.hpp:
// 24 at 100 scans/s, 5 at 10).
pipeline::PipelineConfig hdl64e_config(const pipeline::PipelineConfig& base,
                                       std::uint32_t sectors) {
  pipeline::PipelineConfig c = base;
  c.lidar.model = hal::velodyne::Model::kHdl64e;
  c.lidar.hdl64e_return_mode = hal::velodyne::ReturnMode::kDual;
  c.lidar.sectors_per_revolution = sectors;
  c.lidar.scan_capacity_points = sectors == 1 ? std::size_t{1} << 18U : std::size_t{1} << 15U;
  c.lidar.scan_slots = sectors == 1 ? 6 : 32;
  c.map.mount.z = kHdl64eMountM;
  return c;
}

// Offline CPU: VLP-16, then the HDL-64E drives in sectors and whole revolutions.
void offline_figures(const Input& vlp_in, const Input& edges, const Input& every,
                     const config::FirmwareConfig& fw) {
  firmware::warm_up(fw.pipeline);
  const auto vlp_cal = hal::velodyne::default_calibration(fw.pipeline.lidar.model);
  print_stage("vlp16", best_of_three(vlp_in, fw.pipeline, *vlp_cal));
  const hal::velodyne::Calibration cal = hal::velodyne::simulated_hdl64e_calibration();
  print_stage("hdl64e_dual_edges", best_of_three(edges, hdl64e_config(fw.pipeline, 10), cal));
  print_stage("hdl64e_dual_every_echo", best_of_three(every, hdl64e_config(fw.pipeline, 10), cal));
  print_stage("hdl64e_dual_every_echo_whole_revolutions",
              best_of_three(every, hdl64e_config(fw.pipeline, 1), cal));
  // What the fine-step detector costs: the same run with the paper's (eqs. 13-18).
  pipeline::PipelineConfig paper = hdl64e_config(fw.pipeline, 10);
  paper.map.trav.method = TravMethod::kPaper;
  print_stage("hdl64e_dual_every_echo_paper_detector", best_of_three(every, paper, cal));
}

// Instructions per return: this binary again under callgrind, collecting only the loop of
// the input `which` (vlp16, hdl64e).
void callgrind_figure(const std::string& dir, const char* which, const char* tag) {
  if (std::system("command -v valgrind >/dev/null") != 0) {
    return;
  }
  char self[4096] = {};
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n <= 0) {
    return;
  }
  const std::string out = dir + "/callgrind." + which + ".out";
  const std::string txt_path = dir + "/callgrind." + which + ".txt";
  const std::string cmd =
      "valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file=" + out + " " +
      std::string(self, static_cast<std::size_t>(n)) + " --dir " + dir + " --callgrind-child " +
      which + " > " + txt_path + " 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) {
    return;
  }
  std::ifstream cg(out);
  std::ifstream txt(txt_path);
  std::string line;
  unsigned long long ir = 0;
  unsigned long long returns = 0;
  while (std::getline(cg, line)) {
    if (line.rfind("totals:", 0) == 0 || line.rfind("summary:", 0) == 0) {
      ir = std::strtoull(line.c_str() + line.find(':') + 1, nullptr, 10);
    }
  }
  while (std::getline(txt, line)) {
    if (line.rfind("callgrind_returns:", 0) == 0) {
      returns = std::strtoull(line.c_str() + 18, nullptr, 10);
    }
  }
  if (ir > 0 && returns > 0) {
    std::printf("%s_instructions_per_return: %.0f instructions (callgrind, x86-64-v3)\n", tag,
                static_cast<double>(ir) / static_cast<double>(returns));
  }
}

struct BenchArgs {
  double seconds = 6.0;
  double hdl_seconds = 2.0;
  std::string callgrind_child;
  std::string dir = "/tmp/terrastat_bench_firmware";  // the generated drives and callgrind files
  bool with_callgrind = true;
  bool with_threaded = true;
  bool busy_cpus = false;  // the threaded runs again with no CPU idle (busy_cpus.hpp)
};

// False on a bad command line (said).
bool parse_args(int argc, char** argv, BenchArgs& b) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      b.seconds = std::atof(argv[++i]);
    } else if (a == "--hdl-seconds" && i + 1 < argc) {
      b.hdl_seconds = std::atof(argv[++i]);
    } else if (a == "--dir" && i + 1 < argc) {
      b.dir = argv[++i];
    } else if (a == "--callgrind-child" && i + 1 < argc) {
      b.callgrind_child = argv[++i];
    } else if (a == "--no-callgrind") {
      b.with_callgrind = false;
    } else if (a == "--no-threaded") {
      b.with_threaded = false;
    } else if (a == "--busy-cpus") {
      b.busy_cpus = true;
    } else {
      std::fprintf(stderr,
                   "usage: bench_firmware [--seconds S] [--hdl-seconds S] [--dir DIR] "
                   "[--no-callgrind] [--no-threaded] [--busy-cpus]\n");
      return false;
    }
  }
  if (!(b.seconds > 0.0 && b.seconds <= 60.0) || !(b.hdl_seconds > 0.0 && b.hdl_seconds <= 30.0)) {
    std::fprintf(stderr, "bench_firmware: --seconds in (0, 60], --hdl-seconds in (0, 30]\n");
    return false;
  }
  return true;
}

// The threaded runs: VLP-16, HDL-64E every echo, and the same with the paper's detector (what
// the executive costs beside a pipeline a third of the size: the threaded overhead is mostly
// per wake-up, not per return), then, asked, all again with no CPU idle (busy_cpus.hpp: what
// the machine's idle state costs them). False on failure.
bool all_threaded(const BenchArgs& args, const Paths& vlp, const Paths& every, const Input& vlp_in,
                  const Input& every_in, const config::FirmwareConfig& fw,
                  const hal::velodyne::Calibration& hdl_cal) {
  const pipeline::PipelineConfig hdl = hdl64e_config(fw.pipeline, 10);
  pipeline::PipelineConfig paper = hdl;
  paper.map.trav.method = TravMethod::kPaper;
  const auto both = [&](const std::string& suffix) {
    return bench::threaded_figures(("vlp16" + suffix).c_str(), vlp.pcap, vlp.ins,
                                   lidar_seconds(vlp_in), fw, fw.pipeline, std::nullopt) &&
           bench::threaded_figures(("hdl64e_dual_every_echo" + suffix).c_str(), every.pcap,
                                   every.ins, lidar_seconds(every_in), fw, hdl, hdl_cal) &&
           bench::threaded_figures(("hdl64e_dual_every_echo_paper_detector" + suffix).c_str(),
                                   every.pcap, every.ins, lidar_seconds(every_in), fw, paper,
                                   hdl_cal);
  };
  if (!both("")) {
    return false;
  }
  if (!args.busy_cpus) {
    return true;
  }
  const bench::BusyCpus busy;
  std::printf("busy_cpus_spinners: %zu threads (%zu refused)\n", busy.spinners(), busy.failures());
  if (busy.failures() > 0) {
    std::fprintf(stderr,
                 "bench_firmware: --busy-cpus: %zu of %zu spinners could not be pinned "
                 "or put in SCHED_IDLE\n",
                 busy.failures(), busy.spinners());
    return false;
  }
  return both("_busy_cpus");
}

}  // namespace

int main(int argc, char** argv) {
  BenchArgs args;
  if (!parse_args(argc, argv, args)) {
    return 2;
  }
  const std::string& callgrind_child = args.callgrind_child;
  const std::string& dir = args.dir;
  const Paths vlp{dir + "/drive.pcap", dir + "/drive.bin"};
  const Paths edges{dir + "/hdl64e-edges.pcap", dir + "/hdl64e-edges.bin"};
  const Paths every{dir + "/hdl64e-every.pcap", dir + "/hdl64e-every.bin"};
  if (callgrind_child.empty()) {
    (void)std::system(("mkdir -p " + dir).c_str());
    // The HDL-64E casts ~13 s per second of drive (2 rays per firing) on this machine.
    if (!generate(vlp16_drive(args.seconds), vlp) ||
        !generate(hdl64e_drive(args.hdl_seconds, 1.0), edges) ||
        !generate(hdl64e_drive(args.hdl_seconds, 0.0), every)) {
      return 1;
    }
  }
  auto loaded = config::load_file(TERRASTAT_DEFAULT_CONFIG);
  if (!loaded.error.empty()) {
    std::fprintf(stderr, "bench_firmware: %s\n", loaded.error.c_str());
    return 1;
  }
  const auto& fw = loaded.config.firmware;
  const hal::velodyne::Calibration hdl_cal = hal::velodyne::simulated_hdl64e_calibration();
  if (!callgrind_child.empty()) {
    const bool hdl = callgrind_child == "hdl64e";
    Input in;
    if (!load_or_say(hdl ? every : vlp, in)) {
      return 1;
    }
    const StageCpu s =
        hdl ? offline(in, hdl64e_config(fw.pipeline, 10), hdl_cal, true)
            : offline(in, fw.pipeline, *hal::velodyne::default_calibration(fw.pipeline.lidar.model),
                      true);
    std::printf("callgrind_returns: %llu\n", static_cast<unsigned long long>(s.returns));
    return 0;
  }
  Input vlp_in;
  Input edges_in;
  Input every_in;
  if (!load_or_say(vlp, vlp_in) || !load_or_say(edges, edges_in) || !load_or_say(every, every_in)) {
    return 1;
  }
  firmware::warm_up(fw.pipeline);
  offline_figures(vlp_in, edges_in, every_in, fw);
  if (args.with_threaded && !all_threaded(args, vlp, every, vlp_in, every_in, fw, hdl_cal)) {
    return 1;
  }
  if (args.with_callgrind) {
    callgrind_figure(dir, "vlp16", "vlp16");
    callgrind_figure(dir, "hdl64e", "hdl64e_dual_every_echo");
  }
  return 0;
}
