// The whole pipeline's cost (issue 10): CPU per second of VLP-16 input and of HDL-64E-rate
// input (2.2 M points/s), per-task WCET and p99 on the threaded executive, RSS, the
// scan -> published-snapshot latency, and instructions per lidar return (callgrind).
// Targets: HDL-64E dual rate at <= 10 % of one core; latency p99 <= 15 ms.
//
// Input: a simulated drive in wire formats (tools/sim/wire_writer), generated here.
//   offline     the pipeline's step functions on one thread, as `terrastat replay --pcap`
//               runs them (10 ms map ticks on the data clock), thread CPU time per stage.
//   hdl-rate    the same capture with its clock compressed K-fold (capture times, ToH stamps
//               and INS times divided by K, so the lidar spins and the vehicle drives K times
//               faster) until the returns reach 2.2 M/s: every stage sees HDL-64E-dual
//               rates; the map task runs K times as many scans per job (each a step with
//               its own traversability update), an upper bound on what a real HDL-64E's
//               fewer, denser scans cost.
//   threaded    terrastatd's replay at 1x on the executive: per-task WCET, p99, misses,
//               latency (the data clock: last return of a scan -> end of the map job
//               that published it, which includes waiting for the INS pose after it).
//   callgrind   re-runs itself under valgrind's callgrind with collection on only around
//               the offline loop: instructions per return (stable on a noisy machine and
//               what carries over to the ECU's cores, modulo ISA).
#include <sys/resource.h>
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
#include "firmware/replay_run.hpp"
#include "firmware/task_set.hpp"
#include "hal/ins/attitude.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_encode.hpp"
#include "hal/ins/novatel_framer.hpp"
#include "hal/ins/time_base.hpp"
#include "hal/velodyne/calibration.hpp"
#include "hal/velodyne/packet_format.hpp"
#include "hal/velodyne/pcap_reader.hpp"
#include "pipeline/stages.hpp"
#include "tools/sim/wire_writer.hpp"

using namespace terrastat;

namespace {

double cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

struct Datagram {
  TimeNs capture_utc_ns;
  std::vector<std::uint8_t> bytes;
};
struct InsFrame {
  TimeNs t_gps_ns;
  std::vector<std::byte> bytes;
};

struct Input {
  std::vector<Datagram> lidar;
  std::vector<InsFrame> ins;
  std::uint64_t returns = 0;
  double seconds = 0.0;
};

bool load(const std::string& pcap, const std::string& ins_path, Input& in) {
  hal::velodyne::PcapReader r;
  std::string err;
  if (!r.open(pcap, &err)) {
    std::fprintf(stderr, "bench_firmware: %s\n", err.c_str());
    return false;
  }
  hal::velodyne::UdpDatagram d;
  while (r.next(d)) {
    in.lidar.push_back({d.capture_time_ns, {d.payload.begin(), d.payload.end()}});
  }
  std::ifstream f(ins_path, std::ios::binary);
  std::vector<char> raw((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  hal::novatel::Framer framer;
  std::span<const std::byte> rest(reinterpret_cast<const std::byte*>(raw.data()), raw.size());
  hal::novatel::Frame fr;
  hal::novatel::Message m;
  while (!rest.empty()) {
    const std::size_t n = framer.write(rest);
    rest = rest.subspan(n);
    while (framer.next(fr)) {
      if (hal::novatel::decode(fr, m) == hal::novatel::DecodeResult::kOk) {
        if (const auto t = hal::ins::gps_time_from_ms(m.header.week, m.header.ms_of_week)) {
          in.ins.push_back({*t, {fr.bytes.begin(), fr.bytes.end()}});
        }
      }
    }
    if (n == 0) {
      break;
    }
  }
  return !in.lidar.empty() && !in.ins.empty();
}

// The same input with its clock compressed k-fold about its first datum (see the header).
Input compressed(const Input& in, double k, int leap) {
  Input out;
  const TimeNs gps0 = in.ins.front().t_gps_ns;
  const TimeNs utc0 = gps0 + pipeline::kUnixToGpsEpochNs - static_cast<TimeNs>(leap) * kNsPerS;
  const auto squeeze = [k](TimeNs t, TimeNs t0) {
    return t0 + static_cast<TimeNs>(std::llround(static_cast<double>(t - t0) / k));
  };
  for (const Datagram& d : in.lidar) {
    if (d.bytes.size() != hal::velodyne::kDataPacketSize) {
      continue;  // position packets: the PPS state does not cost anything worth measuring
    }
    Datagram c = d;
    // The packet's own time from its ToH stamp, resolved against its capture time.
    const std::uint32_t toh = hal::velodyne::data_packet_toh_us(d.bytes);
    const TimeNs hour = (d.capture_utc_ns / terrastat::kNsPerHour) * terrastat::kNsPerHour;
    TimeNs t = hour + static_cast<TimeNs>(toh) * kNsPerUs;
    if (t > d.capture_utc_ns + terrastat::kNsPerHour / 2) {
      t -= terrastat::kNsPerHour;
    }
    const TimeNs ts = squeeze(t, utc0);
    hal::velodyne::store_le32(c.bytes.data() + hal::velodyne::kStampOffset,
                              static_cast<std::uint32_t>((ts % terrastat::kNsPerHour) / kNsPerUs));
    c.capture_utc_ns = squeeze(d.capture_utc_ns, utc0);
    out.lidar.push_back(std::move(c));
  }
  hal::novatel::Framer framer;
  for (const InsFrame& f : in.ins) {
    (void)framer.write(f.bytes);
    hal::novatel::Frame fr;
    hal::novatel::Message m;
    while (framer.next(fr)) {
      if (hal::novatel::decode(fr, m) != hal::novatel::DecodeResult::kOk) {
        continue;
      }
      auto* pva = std::get_if<hal::novatel::InsPva>(&m.body);
      if (pva == nullptr) {
        continue;
      }
      const TimeNs t = squeeze(f.t_gps_ns, gps0);
      hal::novatel::Header h = m.header;
      h.week = static_cast<std::uint16_t>(t / hal::ins::kNsPerWeek);
      h.ms_of_week = static_cast<std::uint32_t>((t % hal::ins::kNsPerWeek) / kNsPerMs);
      pva->week = h.week;
      pva->seconds = static_cast<double>(t % hal::ins::kNsPerWeek) * 1e-9;
      pva->east_mps *= k;
      std::array<std::byte, hal::novatel::kInsPvaXFrameBytes> buf{};
      const std::size_t n = hal::novatel::encode_inspvax(h, *pva, buf);
      out.ins.push_back({t, {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)}});
    }
  }
  out.returns = in.returns;
  out.seconds = in.seconds / k;
  return out;
}

struct StageCpu {
  double lidar = 0, ins = 0, map = 0, global = 0;
  std::uint64_t returns = 0;
  std::uint64_t scans = 0;
  double data_s = 0;
  [[nodiscard]] double total() const { return lidar + ins + map + global; }
};

// The offline loop: terrastat replay's order (lidar and INS up to the tick, one map job,
// one global drain), thread CPU per stage.
StageCpu offline(const Input& in, const pipeline::PipelineConfig& cfg, bool callgrind) {
  const auto cal = hal::velodyne::default_calibration(cfg.lidar.model);
  auto p = std::make_unique<pipeline::Pipeline>(cfg, *cal);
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
  s.scans = p->map().counters().scans_ingested;
  // Rates per second of lidar data (the INS runs half a second longer on each side).
  s.data_s = static_cast<double>(gps_of(in.lidar.back().capture_utc_ns) -
                                 gps_of(in.lidar.front().capture_utc_ns)) *
             1e-9;
  return s;
}

void print_stage(const char* tag, const StageCpu& s) {
  const double rate = static_cast<double>(s.returns) / s.data_s;
  std::printf("%s_returns_per_s: %.0f points/s\n", tag, rate);
  std::printf("%s_scans_per_s: %.0f scans/s\n", tag, static_cast<double>(s.scans) / s.data_s);
  std::printf("%s_cpu_total: %.2f %% of one core\n", tag, 100.0 * s.total() / s.data_s);
  std::printf("%s_cpu_lidar: %.2f %% of one core\n", tag, 100.0 * s.lidar / s.data_s);
  std::printf("%s_cpu_ins: %.2f %% of one core\n", tag, 100.0 * s.ins / s.data_s);
  std::printf("%s_cpu_map: %.2f %% of one core\n", tag, 100.0 * s.map / s.data_s);
  std::printf("%s_cpu_global: %.2f %% of one core\n", tag, 100.0 * s.global / s.data_s);
  std::printf("%s_ns_per_return: %.1f ns\n", tag, 1e9 * s.total() / static_cast<double>(s.returns));
}

long rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

namespace {

// Offline CPU at VLP-16 rate and at HDL-64E dual rate (best of three each).
void offline_figures(const Input& in, const config::FirmwareConfig& fw) {
  firmware::warm_up(fw.pipeline);
  // Offline, VLP-16 rate: best of three (the machine is shared).
  StageCpu vlp;
  for (int rep = 0; rep < 3; ++rep) {
    const StageCpu s = offline(in, fw.pipeline, false);
    if (rep == 0 || s.total() < vlp.total()) {
      vlp = s;
    }
  }
  print_stage("vlp16", vlp);
  // HDL-64E dual rate: compress until 2.2 M returns/s.
  const double k = 2.2e6 / (static_cast<double>(vlp.returns) / vlp.data_s);
  const Input fast = compressed(in, k, fw.pipeline.lidar.leap_seconds);
  StageCpu hdl;
  for (int rep = 0; rep < 3; ++rep) {
    const StageCpu s = offline(fast, fw.pipeline, false);
    if (rep == 0 || s.total() < hdl.total()) {
      hdl = s;
    }
  }
  std::printf("hdl_rate_compression: %.1f x\n", k);
  print_stage("hdl64e_dual_rate", hdl);
  // The same rate in whole revolutions (one scan per revolution): fewer, denser scans,
  // closer to an HDL-64E's 10 Hz x 10 sectors than the compressed VLP-16's sectors.
  pipeline::PipelineConfig whole = fw.pipeline;
  whole.lidar.sectors_per_revolution = 1;
  whole.lidar.scan_capacity_points = std::size_t{1} << 16U;
  StageCpu hdl1;
  for (int rep = 0; rep < 3; ++rep) {
    const StageCpu s = offline(fast, whole, false);
    if (rep == 0 || s.total() < hdl1.total()) {
      hdl1 = s;
    }
  }
  print_stage("hdl64e_dual_rate_whole_revolutions", hdl1);
}

// terrastatd's threaded 1x replay. False on failure.
bool threaded_figures(const std::string& pcap, const std::string& ins,
                      const config::FirmwareConfig& fw) {
  // Threaded 1x on the executive.
  firmware::ReplayRunOptions o;
  o.pcap_path = pcap;
  o.ins_path = ins;
  o.allow_non_rt = true;
  o.pipeline = fw.pipeline;
  o.tasks = firmware::task_params(fw.tasks);
  const auto rep = firmware::run_replay(o);
  if (!rep.error.empty()) {
    std::fprintf(stderr, "bench_firmware: %s\n", rep.error.c_str());
    return false;
  }
  std::printf("threaded_realtime: %s\n", rep.realtime ? "yes" : "no (SCHED_FIFO refused)");
  for (const auto& t : rep.tasks) {
    std::printf("task_%s_wcet: %.1f us\n", t.name.c_str(), static_cast<double>(t.wcet_ns) * 1e-3);
    std::printf("task_%s_p99: %.1f us\n", t.name.c_str(),
                static_cast<double>(t.p99_exec_ns) * 1e-3);
    std::printf("task_%s_misses: %llu\n", t.name.c_str(),
                static_cast<unsigned long long>(t.misses));
  }
  std::printf("latency_scan_to_snapshot_p50: %.2f ms\n",
              static_cast<double>(rep.latency_p50_ns) * 1e-6);
  std::printf("latency_scan_to_snapshot_p99: %.2f ms\n",
              static_cast<double>(rep.latency_p99_ns) * 1e-6);
  std::printf("latency_scan_to_snapshot_max: %.2f ms\n",
              static_cast<double>(rep.latency_max_ns) * 1e-6);
  std::printf("rss_max: %.1f MiB\n", static_cast<double>(rss_kib()) / 1024.0);
  return true;
}

// Instructions per return: this binary again under callgrind, collecting only the loop.
void callgrind_figure(const std::string& dir) {
  // Instructions per return, under callgrind, collection around the offline loop only.
  if (std::system("command -v valgrind >/dev/null") == 0) {
    char self[4096] = {};
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    if (n > 0) {
      const std::string out = dir + "/callgrind.out";
      const std::string cmd =
          "valgrind --tool=callgrind --collect-atstart=no --callgrind-out-file=" + out + " " +
          std::string(self, static_cast<std::size_t>(n)) + " --callgrind-child > " + dir +
          "/callgrind.txt 2>/dev/null";
      if (std::system(cmd.c_str()) == 0) {
        std::ifstream cg(out);
        std::ifstream txt(dir + "/callgrind.txt");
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
          std::printf("instructions_per_return: %.0f instructions (callgrind, x86-64-v3)\n",
                      static_cast<double>(ir) / static_cast<double>(returns));
        }
      }
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 6.0;
  bool callgrind_child = false;
  bool with_callgrind = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (a == "--callgrind-child") {
      callgrind_child = true;
    } else if (a == "--no-callgrind") {
      with_callgrind = false;
    } else {
      std::fprintf(stderr, "usage: bench_firmware [--seconds S] [--no-callgrind]\n");
      return 2;
    }
  }
  const std::string dir = "/tmp/terrastat_bench_firmware";
  const std::string pcap = dir + "/drive.pcap";
  const std::string ins = dir + "/drive.bin";
  if (!callgrind_child) {
    (void)std::system(("mkdir -p " + dir).c_str());
    sim::WireConfig w;
    w.drive.length_m = 2.0 * seconds;
    const auto r = sim::write_wire_drive(sim::Scene::demo(), w, pcap, ins);
    if (!r.error.empty()) {
      std::fprintf(stderr, "bench_firmware: %s\n", r.error.c_str());
      return 1;
    }
  }
  auto loaded = config::load_file(TERRASTAT_DEFAULT_CONFIG);
  if (!loaded.error.empty()) {
    std::fprintf(stderr, "bench_firmware: %s\n", loaded.error.c_str());
    return 1;
  }
  const auto& fw = loaded.config.firmware;
  Input in;
  if (!load(pcap, ins, in)) {
    std::fprintf(stderr, "bench_firmware: cannot read the generated input\n");
    return 1;
  }
  if (callgrind_child) {
    const StageCpu s = offline(in, fw.pipeline, true);
    std::printf("callgrind_returns: %llu\n", static_cast<unsigned long long>(s.returns));
    return 0;
  }
  firmware::warm_up(fw.pipeline);
  offline_figures(in, fw);
  if (!threaded_figures(pcap, ins, fw)) {
    return 1;
  }
  if (with_callgrind) {
    callgrind_figure(dir);
  }
  return 0;
}
