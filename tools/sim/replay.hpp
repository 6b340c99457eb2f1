#pragma once
// Replays a point/pose sequence into the local terrain map, which hands its cells to the
// global map as it scrolls; at the end the local map is handed over whole.
#include <memory>

#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/terrain_map.hpp"
#include "tools/sim/sequence_file.hpp"

namespace terrastat::sim {

struct ReplayResult {
  std::unique_ptr<GlobalTerrainMap> global;
  IngestCounts counts;
  std::size_t batches = 0;
};

ReplayResult replay(const Sequence& seq, const TerrainMapConfig& local,
                    const GlobalMapConfig& global);

}  // namespace terrastat::sim
