#include "firmware/run_options.hpp"

#include <cmath>

#include "firmware/task_set.hpp"

namespace terrastat::firmware {

RunOptions run_options(const CommandLine& cli, const config::Config& cfg, const SignalWatch& sig) {
  const auto& fw = cfg.firmware;
  RunOptions o;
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
  o.tasks = task_params(fw.tasks);
  o.watermark_lag_ns = static_cast<TimeNs>(fw.executive.watermark_lag_s * 1e9);
  o.max_replay_bytes = static_cast<std::size_t>(fw.replay_max_bytes);
  o.global_worker_cpu = fw.executive.global_worker_cpu;
  o.stop_after_ns = static_cast<TimeNs>(cli.stop_after_s * 1e9);
  o.progress = cli.progress && !o.live;  // live has no end to count towards
  o.map_dir = cli.out + "/maps";         // hal::FileTileStore: tiles, manifests, its lock
  o.resume = cli.resume;
  o.stop_request = &sig.stop_requested();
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

}  // namespace terrastat::firmware
