#pragma once
// One terrastatd run: the pipeline's stages as executive tasks, fed live (the Velodyne UDP
// receiver and the INS on serial or CAN: threaded only) or from a capture and an INS stream
// held in memory (hal/replay), on the threaded executive at 1× or on the virtual clock
// (single thread, modelled job costs: deterministic, as fast as the CPU allows). The global maps
// are owned by one non-real-time worker thread (threaded) or drained between simulated slices
// (virtual). Start-up order: allocate everything, warm up, init the executive, "init complete" (no
// allocation from here on the task paths), start on a period boundary.
//
// daemon_run.cpp holds that order and the end; the parts: run_sources (the inputs),
// pipeline_setup (the pipeline and its map folder), can_output_setup, warm_up, run_state
// (what the tasks share), task_entries and monitor_task (the task bodies), virtual_run and
// threaded_run (the two executives), global_worker (the non-real-time side), run_report
// and counter_lines (the figures for the summary).
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "config/can_config.hpp"
#include "core/cancost/can_output_config.hpp"
#include "core/terrain/tile_store.hpp"
#include "core/trav/rollover/rollover.hpp"
#include "firmware/cost_publisher.hpp"
#include "firmware/task_set.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/memory_plan.hpp"
#include "pipeline/stages.hpp"

namespace terrastat::firmware {

class SdNotifier;

struct RunOptions {
  std::string pcap_path;
  std::string ins_path;
  bool virtual_clock = false;
  // Live input instead of the files: the Velodyne UDP receiver and the INS serial port
  // (live_source.hpp), threaded only; runs until a stop request.
  bool live = false;
  config::LiveInputConfig live_input;
  bool allow_non_rt = false;  // threaded: run (loudly) without SCHED_FIFO / mlockall
  int top_priority = 80;
  TimeNs stop_timeout_ns = 200 * kNsPerMs;  // [executive] stop_timeout_s
  std::string audit_log_dir;                // threaded: one audit log per boot in it; empty: none
  pipeline::PipelineConfig pipeline;
  TaskSetParams tasks = task_params(config::kDefaultTaskSet);
  TimeNs watermark_lag_ns = 2 * kNsPerMs;
  std::size_t max_replay_bytes = std::size_t{1} << 31U;
  TimeNs stop_after_ns = 0;  // data time after which to stop (0: the whole replay)
  bool progress = false;     // a progress line on stderr every second of wall time
  const std::atomic<bool>* stop_request = nullptr;         // set by the signal handler thread
  std::uint64_t (*allocation_count)() noexcept = nullptr;  // counting allocator, if linked
  int global_worker_cpu = -1;                              // -1: anywhere
  // The global maps' folder (hal::FileTileStore: cold tiles, checkpoints); empty: RAM only.
  std::string map_dir;
  bool resume = false;  // continue the folder's checkpoint (else refuse a folder that has one)
  // CAN cost output (core/cancost protocol), if set: to a candump log (can_log_path), or
  // with can_socket on the SocketCAN interface can_section.interface (live).
  std::optional<cancost::CanOutputConfig> can;
  std::string can_log_path;
  bool can_socket = false;
  config::CanOutputSection can_section;  // interface and queue check for can_socket
  // GPIO roles (gpio_roles.hpp); every role unset: none opened.
  config::GpioRolesConfig gpio;
  // systemd notification (sd_notify.hpp), opened by the caller; null or off: none sent.
  // READY=1 after init complete, WATCHDOG=1 from the monitor (threaded only) while healthy
  // with at most watchdog_max_misses deadline misses per interval (watchdog_gate.hpp),
  // STOPPING=1 when shutdown begins.
  SdNotifier* notify = nullptr;
  std::uint64_t watchdog_max_misses = 0;
  // Fault injection (tests): map job number stall_map_job busy-runs stall_map_ns first.
  std::uint64_t stall_map_job = 0;
  TimeNs stall_map_ns = 0;
  // The lidar's calibration; none: the model's built-in table (there is none for the
  // HDL-64E: bench_firmware passes the simulated unit's, hal/velodyne/encoder.hpp).
  std::optional<hal::velodyne::Calibration> lidar_calibration;
};

struct TaskFigures {
  std::string name;
  std::uint64_t jobs = 0;
  std::uint64_t misses = 0;
  std::uint64_t overruns = 0;
  std::uint64_t skipped = 0;
  TimeNs wcet_ns = 0;
  TimeNs p99_exec_ns = 0;
  TimeNs period_ns = 0;
  int priority = 0;
  TimeNs thread_cpu_ns = 0;  // threaded: the task thread's whole CPU time (0: virtual clock)
};

struct RunReport {
  std::string error;                     // empty on success
  pipeline::PipelineMemory memory_plan;  // what open_pipeline planned (pipeline/memory_plan.hpp)
  bool stopped_by_signal = false;
  bool realtime = false;  // SCHED_FIFO and mlockall held
  std::uint64_t allocations_after_init = 0;
  bool allocations_counted = false;
  double data_seconds = 0.0;
  double wall_seconds = 0.0;
  std::vector<TaskFigures> tasks;
  PublisherCounts published;
  std::uint64_t snapshot_hash = 0;
  std::uint64_t snapshots = 0;
  std::uint64_t stuck_reports = 0;      // late episodes the monitor saw (TaskWatch)
  std::uint32_t abandoned_tasks = 0;    // threads stop() had to leave behind
  TimeNs map_late_detection_ns = -1;    // last map late episode: detection after its deadline
  TimeNs stop_ns = 0;                   // how long Executive::stop() took
  TimeNs worker_cpu_ns = 0;             // threaded: the global-map worker thread's CPU time
  std::uint64_t watchdog_pings = 0;     // WATCHDOG=1 sent by the monitor's gate
  std::uint64_t watchdog_withheld = 0;  // intervals judged unhealthy: no ping
  std::uint64_t can_frames = 0;         // CAN frames the transmitter sent to the log
  std::uint64_t can_lines_lost = 0;     // log lines the ring or the file refused
  std::string can_counts;               // the transmitter's and the socket's counters by cause
  std::string gpio_counts;              // the GPIO roles' counters (empty: none used)
  std::string audit_log_file;
  std::string live_counts;  // live: the receiver's and the serial port's counters, by cause
  // Latency from a scan's last packet arriving to the snapshot that holds it (data clock),
  // p50 / p99 / max over the scans.
  TimeNs latency_p50_ns = 0;
  TimeNs latency_p99_ns = 0;
  TimeNs latency_max_ns = 0;
  // Declared before the pipeline, which holds a pointer to it (destroyed after it).
  std::unique_ptr<TileStore> store;
  std::unique_ptr<pipeline::Pipeline> pipeline;  // finished: global maps filled, checkpointed
};

// The whole run, start-up to the end, on the calling (main) thread; blocks until the data
// ends or o.stop_request is set. Error in the report's error (nothing started, or what
// failed); the report owns the finished pipeline.
RunReport run_daemon(const RunOptions& options);

}  // namespace terrastat::firmware
