#include "tools/sim/replay.hpp"

#include <cmath>

#include "hal/replay/replay_feed.hpp"
#include "hal/velodyne/calibration.hpp"
#include "pipeline/global_stage.hpp"
#include "pipeline/map_stage.hpp"

namespace terrastat::sim {
namespace {

// Poses every 0.5 m over the last `length` metres of a path.
std::vector<PathPose> last_metres(const std::vector<PathPose>& all_in, double length) {
  std::vector<PathPose> all;
  for (const PathPose& p : all_in) {
    if (all.empty() || std::hypot(p.x - all.back().x, p.y - all.back().y) >= 0.5) {
      all.push_back(p);
    }
  }
  const auto keep = static_cast<std::size_t>(length / 0.5);
  if (all.size() > keep) {
    all.erase(all.begin(), all.end() - static_cast<std::ptrdiff_t>(keep));
  }
  return all;
}

void evaluate_rollover(const TerrainMap& map, const RolloverConfig& cfg,
                       const std::vector<PathPose>& driven, double length, ReplayResult& r) {
  RolloverAnalyzer roll(cfg, map.resolution());
  r.path = last_metres(driven, length);
  r.roll.resize(r.path.size());
  r.path_roll = roll.evaluate_path(map, r.path, r.roll);
}

}  // namespace

ReplayResult replay(const Sequence& seq, const ReplayOptions& o) {
  ReplayResult r;
  const Pose start = seq.batches.empty() ? Pose{} : seq.batches.front().reported;
  pipeline::MapStageConfig mc;
  mc.terrain = o.local;
  mc.trav = o.trav;
  mc.mount = seq.mount;
  // Batches carry one pose each and every return is stamped with it: the whole batch is
  // one chunk, so each return is placed with exactly the reported pose.
  mc.chunk_points = 65536;
  pipeline::MapStage map(mc, start.x, start.y);
  pipeline::GlobalStage global(o.global, o.local.resolution_m * o.local.block_cells);
  std::vector<PathPose> driven;
  for (const Batch& b : seq.batches) {
    map.add_pose(b.reported);
    driven.push_back(PathPose{b.reported.x, b.reported.y, b.reported.yaw});
    if (b.points.empty()) {
      continue;
    }
    const pipeline::ScanView v{b.points, pipeline::GpsNs{b.reported.t_ns},
                               pipeline::GpsNs{b.reported.t_ns}};
    // Single-threaded: the global maps are the sinks directly.
    map.ingest(v, &global.terrain(), &global.trav());
  }
  r.counts = map.counters().ingest;
  r.batches = map.counters().scans_ingested;
  r.final_layer = map.trav().layer();
  evaluate_rollover(map.terrain(), o.rollover, driven, o.rollover_path_m, r);
  map.handover_all(global.terrain(), global.trav());
  r.global = global.take_terrain();
  r.global_trav = global.take_trav();
  return r;
}

ReplayResult replay_wire(const std::string& pcap_path, const std::string& ins_path,
                         const WireReplayOptions& o, std::string* error) {
  ReplayResult r;
  hal::replay::ReplayFeed feed;
  if (!feed.load(pcap_path, ins_path, o.max_bytes, error)) {
    return r;
  }
  const auto cal = hal::velodyne::default_calibration(o.pipeline.lidar.model);
  if (!cal) {
    *error = "no built-in calibration for the configured lidar model";
    return r;
  }
  auto p = std::make_unique<pipeline::Pipeline>(o.pipeline, *cal);
  const int leap = o.pipeline.lidar.leap_seconds;
  const auto capture_gps = [leap](const hal::replay::Datagram& d) {
    return pipeline::gps_from_realtime(pipeline::RealtimeNs{d.capture_realtime_ns}, leap).ns;
  };
  const TimeNs first_lidar = capture_gps(feed.datagrams().front());
  const TimeNs end = std::max(capture_gps(feed.datagrams().back()), feed.last_ins_gps_ns());
  // Ticks on the data clock from the first datum, one map job each; the lidar and INS
  // inputs up to the tick arrive first, as on the executive (higher-priority tasks).
  TimeNs t = std::min(first_lidar, feed.first_ins_gps_ns());
  t -= t % o.tick_ns;
  hal::replay::Cursor lidar;
  hal::replay::Cursor ins;
  std::vector<PathPose> driven;
  for (; t <= end + o.tick_ns; t += o.tick_ns) {
    lidar.take_until(feed.datagrams(), t, capture_gps, [&](const hal::replay::Datagram& d) {
      p->lidar_datagram(feed.payload(d), pipeline::RealtimeNs{d.capture_realtime_ns});
    });
    ins.take_until(
        feed.ins_frames(), t, [](const hal::replay::InsFrameRef& f) { return f.t_gps_ns; },
        [&](const hal::replay::InsFrameRef& f) { p->ins_bytes(feed.ins_bytes(f)); });
    p->map_job(pipeline::GpsNs{t - o.watermark_lag_ns}, pipeline::MonoNs{t});
    p->global_step(pipeline::kCellRingCapacity);
    const auto& h = p->map().poses();
    if (h.size() > 0) {
      const Pose& q = h.newest();
      if (driven.empty() || driven.back().x != q.x || driven.back().y != q.y) {
        driven.push_back(PathPose{q.x, q.y, q.yaw});
      }
    }
  }
  // Rollover on the local map before its cells are handed over at the end.
  p->lidar_flush();
  r.final_layer = p->map().trav().layer();
  evaluate_rollover(p->map().terrain(), o.rollover, driven, o.rollover_path_m, r);
  p->finish();
  r.counts = p->map().counters().ingest;
  r.batches = p->map().counters().scans_ingested;
  r.snapshot_hash = p->snapshot_hash();
  r.snapshots = p->map().counters().publications;
  r.global = p->global().take_terrain();
  r.global_trav = p->global().take_trav();
  return r;
}

}  // namespace terrastat::sim
