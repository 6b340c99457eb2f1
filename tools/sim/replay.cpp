#include "tools/sim/replay.hpp"

#include <cmath>

#include "core/trav/trav_grid.hpp"

namespace terrastat::sim {
namespace {

// Poses of the driven path, every 0.5 m, over its last `length` metres.
std::vector<PathPose> driven_path(const Sequence& seq, double length) {
  std::vector<PathPose> all;
  for (const Batch& b : seq.batches) {
    const PathPose p{b.reported.x, b.reported.y, b.reported.yaw};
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

GlobalMapConfig trav_extent(const ReplayOptions& o) {
  GlobalMapConfig g = o.global;
  g.resolution_m = o.local.resolution_m * o.local.block_cells;
  return g;
}

}  // namespace

ReplayResult replay(const Sequence& seq, const ReplayOptions& o) {
  ReplayResult r;
  r.global = std::make_unique<GlobalTerrainMap>(o.global);
  r.global_trav = std::make_unique<GlobalTravMap>(trav_extent(o));
  const Pose start = seq.batches.empty() ? Pose{} : seq.batches.front().reported;
  TerrainMap map(o.local, start.x, start.y);
  TravGrid trav(map, o.trav);
  for (const Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, r.global.get());
    r.counts += map.ingest(b.points, b.reported, seq.mount);
    trav.update(map, r.global_trav.get());
    ++r.batches;
  }
  r.final_layer = trav.layer();
  RolloverAnalyzer roll(o.rollover, o.local.resolution_m);
  r.path = driven_path(seq, o.rollover_path_m);
  r.roll.resize(r.path.size());
  r.path_roll = roll.evaluate_path(map, r.path, r.roll);
  trav.handover_all(*r.global_trav);
  map.handover_all(*r.global);
  return r;
}

}  // namespace terrastat::sim
