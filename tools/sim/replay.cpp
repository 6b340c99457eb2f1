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
  RolloverAnalysis roll(cfg, map.resolution());
  r.path = last_metres(driven, length);
  r.roll.resize(r.path.size());
  r.path_roll = roll.evaluate_path(map, r.path, r.roll);
}

// The dense outputs and drop totals of a finished global stage; false with `error` set.
bool take_global(pipeline::GlobalStage& g, const std::optional<GlobalMapConfig>& window,
                 ReplayResult& r, std::string* error) {
  std::string err;
  if (window) {
    GlobalMapConfig trav = *window;
    trav.resolution_m = g.trav().config().resolution_m;
    const std::uint64_t budget = g.config().dense_budget_mib;
    r.global = g.terrain().to_dense(grid_spec(*window), budget, err);
    if (r.global) {
      r.global_trav = g.trav().to_dense(grid_spec(trav), budget, err);
    }
  } else {
    r.global = g.dense_terrain(err);
    if (r.global) {
      r.global_trav = g.dense_trav(err);
    }
  }
  r.global_dropped = g.terrain().counters().dropped_total() + g.trav().counters().dropped_total();
  r.global_tiles = g.terrain().known_tiles();
  if (!r.global || !r.global_trav) {
    if (error != nullptr) {
      *error = err;
    }
    return false;
  }
  return true;
}

// The Stanley baseline beside a replay: its store over the map's block window (the
// traversability cells) and the feed from the map's accepted-return hook; none when off.
struct StanleyRun {
  StanleyRun(bool on, const TerrainMap& map, const StanleyConfig& c) : config(c) {
    if (on) {
      const RingWindow& w = map.block_window();
      store = std::make_unique<ReturnStore>(w.nx(), w.ny(), w.origin(),
                                            map.resolution() * map.config().block_cells, c);
      feed.emplace(map, *store);
    }
  }
  ReturnSink* sink() { return feed ? &*feed : nullptr; }
  // The analysis at the newest return's time, into r.stanley_layer.
  void finish(ReplayResult& r) {
    if (!feed) {
      return;
    }
    feed->finish();
    StanleyAnalysis an(*store, config);
    an.run(*store, feed->newest_ns());
    r.stanley_layer = an.layer();
    r.stanley_config = config;
  }
  StanleyConfig config;
  std::unique_ptr<ReturnStore> store;
  std::optional<StanleyReplayFeed> feed;
};

}  // namespace

void StanleyReplayFeed::absorb(double x, double y, double z, TimeNs t_ns) noexcept {
  finish();
  newest_ns_ = t_ns > newest_ns_ ? t_ns : newest_ns_;
  (void)store_.add(x, y, z, t_ns);  // a refusal is counted by the store
}

void StanleyReplayFeed::finish() noexcept {
  const CellIndex now = map_.block_window().origin();
  if (now != origin_) {
    store_.follow(now);
    origin_ = now;
  }
}

ReplayResult replay(const Sequence& seq, const ReplayOptions& o, std::string* error) {
  std::size_t i = 0;
  return replay_batches(
      seq.mount,
      [&](Batch& b) {
        if (i == seq.batches.size()) {
          return false;
        }
        b = seq.batches[i++];
        return true;
      },
      o, error);
}

ReplayResult replay_batches(const Extrinsic& mount, const BatchSource& next, const ReplayOptions& o,
                            std::string* error) {
  ReplayResult r;
  Batch b;
  Batch ahead;
  bool have = next(b);
  const Pose start = have ? b.reported : Pose{};
  pipeline::MapStageConfig mc;
  mc.terrain = o.local;
  mc.trav = o.trav;
  mc.mount = mount;
  // Without point times, batches carry one pose each and every return is stamped with it:
  // the whole batch is one chunk, so each return is placed with exactly the reported pose.
  mc.chunk_points = o.point_times ? o.point_chunk : 65536;
  pipeline::MapStage map(mc, start.x, start.y);
  pipeline::GlobalStage global(pipeline::at_resolutions(o.global, o.local), nullptr);
  StanleyRun stanley(o.stanley, map.terrain(), o.stanley_config);
  map.set_return_sink(stanley.sink());
  std::vector<PathPose> driven;
  if (have) {
    map.add_pose(b.reported);
  }
  while (have) {
    const bool have_ahead = next(ahead);
    if (have_ahead && o.point_times) {
      map.add_pose(ahead.reported);  // the pose after this batch, to interpolate towards
    }
    driven.push_back(PathPose{b.reported.x, b.reported.y, b.reported.yaw});
    if (!b.points.empty()) {
      const TimeNs first = o.point_times ? b.points.front().t_ns : b.reported.t_ns;
      const TimeNs last = o.point_times ? b.points.back().t_ns : b.reported.t_ns;
      const pipeline::ScanView v{b.points, pipeline::GpsNs{first}, pipeline::GpsNs{last}};
      // Single-threaded: the global maps are the sinks directly.
      map.ingest(v, &global.terrain(), &global.trav());
    }
    if (have_ahead && !o.point_times) {
      map.add_pose(ahead.reported);
    }
    std::swap(b, ahead);
    have = have_ahead;
  }
  r.counts = map.counters().ingest;
  r.batches = map.counters().scans_ingested;
  r.final_layer = map.trav().layer();
  r.final_terrain = std::make_shared<const TerrainMap>(map.terrain());
  stanley.finish(r);
  evaluate_rollover(map.terrain(), o.rollover, driven, o.rollover_path_m, r);
  map.handover_all(global.terrain(), global.trav());
  (void)take_global(global, o.window, r, error);
  return r;
}

ReplayResult replay_wire(const std::string& pcap_path, const std::string& ins_path,
                         const WireReplayOptions& o, std::string* error) {
  ReplayResult r;
  hal::replay::ReplayFeed feed;
  if (!feed.load(pcap_path, ins_path, o.max_bytes, error)) {
    return r;
  }
  const auto cal = o.lidar_calibration ? o.lidar_calibration
                                       : hal::velodyne::default_calibration(o.pipeline.lidar.model);
  if (!cal) {
    *error = "no built-in calibration for the configured lidar model";
    return r;
  }
  auto p = std::make_unique<pipeline::Pipeline>(o.pipeline, *cal);
  StanleyRun stanley(o.stanley, p->map().terrain(), o.stanley_config);
  p->set_return_sink(stanley.sink());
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
  r.final_terrain = std::make_shared<const TerrainMap>(p->map().terrain());
  stanley.finish(r);
  evaluate_rollover(p->map().terrain(), o.rollover, driven, o.rollover_path_m, r);
  p->finish();
  r.counts = p->map().counters().ingest;
  r.batches = p->map().counters().scans_ingested;
  r.snapshot_hash = p->snapshot_hash();
  r.snapshots = p->map().counters().publications;
  r.geodetic = p->ins().geodetic_origin();
  (void)take_global(p->global(), std::nullopt, r, error);
  return r;
}

}  // namespace terrastat::sim
