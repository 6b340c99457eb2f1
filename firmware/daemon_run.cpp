#include "firmware/daemon_run.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "firmware/can_output_setup.hpp"
#include "firmware/counter_lines.hpp"
#include "firmware/global_worker.hpp"
#include "firmware/gpio_roles.hpp"
#include "firmware/pipeline_setup.hpp"
#include "firmware/replay_source.hpp"
#include "firmware/run_report.hpp"
#include "firmware/run_sources.hpp"
#include "firmware/run_state.hpp"
#include "firmware/threaded_run.hpp"
#include "firmware/virtual_run.hpp"
#include "firmware/warm_up.hpp"
#include "hal/storage/atomic_file.hpp"
#include "sched/executive.hpp"

namespace terrastat::firmware {
namespace {

// Live: no end but a stop request; latencies kept for the first hour.
constexpr TimeNs kLiveLatencyWindowNs = 3600 * kNsPerS;

// The data's time span: first datum to the end of the replay (or the stop-after limit).
DataSpan data_span(const hal::replay::ReplayFeed& feed, const RunOptions& o, int leap) {
  DataSpan d;
  d.first_gps = std::min(capture_gps(feed.datagrams().front(), leap), feed.first_ins_gps_ns());
  d.end_gps =
      std::max(capture_gps(feed.datagrams().back(), leap), feed.last_ins_gps_ns()) + 200 * kNsPerMs;
  if (o.stop_after_ns > 0) {
    d.end_gps = std::min(d.end_gps, d.first_gps + o.stop_after_ns);
  }
  return d;
}

std::unique_ptr<RunState> make_run(const RunOptions& o, pipeline::Pipeline& p,
                                   const Sources& sources) {
  auto run = std::make_unique<RunState>();
  run->p = &p;
  run->lidar = sources.lidar.get();
  run->ins = sources.ins.get();
  run->leap = o.pipeline.lidar.leap_seconds;
  run->lag_ns = o.watermark_lag_ns;
  run->virtual_clock = o.virtual_clock;
  run->live = o.live;
  run->tasks = o.tasks;
  run->stall_job = o.stall_map_job;
  run->stall_ns = o.stall_map_ns;
  run->notify = o.notify != nullptr && o.notify->enabled() ? o.notify : nullptr;
  return run;
}

// The data span (live: unbounded) and the latency record's capacity, at start-up.
DataSpan plan_span(const RunOptions& o, const Sources& sources, RunState& run, RunReport& rep) {
  const DataSpan span = o.live ? DataSpan{0, std::numeric_limits<TimeNs>::max()}
                               : data_span(*sources.feed, o, run.leap);
  const TimeNs map_period = o.tasks[static_cast<std::size_t>(TaskId::kMap)].period_ns;
  run.latencies.reserve(
      static_cast<std::size_t>((o.live ? kLiveLatencyWindowNs : span.end_gps - span.first_gps) /
                               map_period) +
      16);
  rep.data_seconds = o.live ? 0.0 : to_seconds(span.end_gps - span.first_gps);
  return span;
}

// 4. The end: last hand-overs and the local maps into the global maps, single-threaded;
// the final checkpoint; the CAN log committed.
void finish_run(const RunOptions& o, RunState& run, CanCostPublisher* can,
                hal::AtomicFileSink* can_log, RunReport& rep) {
  if (run.gpio != nullptr) {
    run.gpio->safe_state();  // before the final checkpoint: nothing claims a valid map now
  }
  rep.pipeline->finish();
  // The final checkpoint: every cell of the run is in the map folder.
  if (rep.store && !rep.pipeline->global_checkpoint() && rep.error.empty()) {
    rep.error = "the final checkpoint of the global maps in " + o.map_dir + " failed";
  }
  fill_results(run, rep);
  if (can != nullptr) {
    (void)drain_can(run);
    rep.can_frames = can->counts().frames;
    rep.can_counts = can_tx_counts(*can);
    if (can_log != nullptr) {
      rep.can_lines_lost = can->lines().refused() + run.can_log_failures;
      if (!can_log->commit() && rep.error.empty()) {
        rep.error = "writing " + o.can_log_path + " failed: " + can_log->error();
      }
    }
  }
  if (run.gpio != nullptr) {
    rep.gpio_counts = run.gpio->describe();
  }
}

}  // namespace

RunReport run_daemon(const RunOptions& o) {
  RunReport rep;
  if (o.live && o.virtual_clock) {
    rep.error = "live input runs on the threaded executive only (no --virtual-clock)";
    return rep;
  }
  // 1. A replay's inputs, whole, into memory (the tasks never touch a file).
  Sources sources;
  if (!o.live && !load_replay(o, sources, rep)) {
    return rep;
  }
  // 2. Every map, ring and buffer; the global maps' folder opened (locked) and started.
  if (!open_pipeline(o, rep)) {
    return rep;
  }
  // Live devices after the allocation: a missing one is an error with nothing started.
  if (o.live && !open_live(o, sources, rep)) {
    return rep;
  }
  auto run = make_run(o, *rep.pipeline, sources);
  const DataSpan span = plan_span(o, sources, *run, rep);
  std::unique_ptr<CanCostPublisher> can;
  std::unique_ptr<hal::AtomicFileSink> can_log;
  std::unique_ptr<CanSocketOutput> can_socket;
  if (!open_can(o, *run, can, can_log, can_socket, rep)) {
    return rep;
  }
  // GPIO roles: outputs requested in their safe state; the PPS line to the INS source.
  GpioRoles gpio;
  if (!gpio.open(o.gpio, &rep.error)) {
    return rep;
  }
  if (gpio.any()) {
    run->gpio = &gpio;
    if (sources.live_ins != nullptr && gpio.pps() != nullptr) {
      sources.live_ins->set_pps(gpio.pps());
    }
  }
  // 3. Warm-up, then the tasks.
  warm_up(o.pipeline);
  const TimeNs wall0 = sched::Executive::now_ns();
  if (o.virtual_clock) {
    run_virtual(o, *run, span, rep);
  } else {
    run_threaded(o, *run, span, rep);
  }
  if (o.progress) {
    std::fputc('\n', stderr);
  }
  rep.wall_seconds = to_seconds(sched::Executive::now_ns() - wall0);
  finish_run(o, *run, can.get(), can_log.get(), rep);
  if (o.live) {
    rep.data_seconds = rep.wall_seconds;  // rates in the summary: per second of the run
    rep.live_counts = live_counts(sources);
  }
  return rep;
}

}  // namespace terrastat::firmware
