#include "tools/bench/threaded_figures.hpp"

#include <sys/resource.h>

#include <cstdio>

#include "firmware/daemon_run.hpp"
#include "firmware/task_set.hpp"

namespace terrastat::bench {
namespace {

long rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

}  // namespace

bool threaded_figures(const char* tag, const std::string& pcap, const std::string& ins,
                      double lidar_s, const config::FirmwareConfig& fw,
                      const pipeline::PipelineConfig& cfg,
                      const std::optional<hal::velodyne::Calibration>& cal) {
  // Threaded 1x on the executive.
  firmware::RunOptions o;
  o.pcap_path = pcap;
  o.ins_path = ins;
  o.allow_non_rt = true;
  o.pipeline = cfg;
  o.lidar_calibration = cal;
  o.tasks = firmware::task_params(fw.tasks);
  const auto rep = firmware::run_daemon(o);
  if (!rep.error.empty()) {
    std::fprintf(stderr, "bench_firmware: %s\n", rep.error.c_str());
    return false;
  }
  std::printf("%s_threaded_realtime: %s\n", tag, rep.realtime ? "yes" : "no (SCHED_FIFO refused)");
  // The run on the executive, every thread's CPU from creation to exit (jobs, releases,
  // sleeps, hand-offs, the global worker) per second of lidar data, as the offline figures
  // above: what they become once the executive runs them (the wake-ups of the INS lead and
  // tail, half a second each side, are counted in: a slight over-statement).
  TimeNs threads_cpu = rep.worker_cpu_ns;
  for (const auto& t : rep.tasks) {
    threads_cpu += t.thread_cpu_ns;
    std::printf("%s_threaded_cpu_%s: %.2f %% of one core\n", tag, t.name.c_str(),
                100.0 * static_cast<double>(t.thread_cpu_ns) * 1e-9 / lidar_s);
  }
  std::printf("%s_threaded_cpu_global_worker: %.2f %% of one core\n", tag,
              100.0 * static_cast<double>(rep.worker_cpu_ns) * 1e-9 / lidar_s);
  std::printf("%s_threaded_cpu_total: %.2f %% of one core\n", tag,
              100.0 * static_cast<double>(threads_cpu) * 1e-9 / lidar_s);
  for (const auto& t : rep.tasks) {
    std::printf("%s_task_%s_wcet: %.1f us\n", tag, t.name.c_str(),
                static_cast<double>(t.wcet_ns) * 1e-3);
    std::printf("%s_task_%s_p99: %.1f us\n", tag, t.name.c_str(),
                static_cast<double>(t.p99_exec_ns) * 1e-3);
    std::printf("%s_task_%s_misses: %llu\n", tag, t.name.c_str(),
                static_cast<unsigned long long>(t.misses));
  }
  std::printf("%s_latency_scan_to_snapshot_p50: %.2f ms\n", tag,
              static_cast<double>(rep.latency_p50_ns) * 1e-6);
  std::printf("%s_latency_scan_to_snapshot_p99: %.2f ms\n", tag,
              static_cast<double>(rep.latency_p99_ns) * 1e-6);
  std::printf("%s_latency_scan_to_snapshot_max: %.2f ms\n", tag,
              static_cast<double>(rep.latency_max_ns) * 1e-6);
  std::printf("%s_rss_max: %.1f MiB\n", tag, static_cast<double>(rss_kib()) / 1024.0);
  return true;
}

}  // namespace terrastat::bench
