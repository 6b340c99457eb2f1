#include "tools/sim/replay.hpp"

namespace terrastat::sim {

ReplayResult replay(const Sequence& seq, const TerrainMapConfig& local,
                    const GlobalMapConfig& global) {
  ReplayResult r;
  r.global = std::make_unique<GlobalTerrainMap>(global);
  const Pose start = seq.batches.empty() ? Pose{} : seq.batches.front().reported;
  TerrainMap map(local, start.x, start.y);
  for (const Batch& b : seq.batches) {
    map.scroll_to(b.reported.x, b.reported.y, r.global.get());
    r.counts += map.ingest(b.points, b.reported, seq.mount);
    ++r.batches;
  }
  map.handover_all(*r.global);
  return r;
}

}  // namespace terrastat::sim
