#pragma once
// Replays a point/pose sequence through the map pipeline: local terrain map (handing its
// cells to the global terrain map as it scrolls), the traversability grid updated
// incrementally after each batch (handing its cells to the global traversability map), and
// at the end the rollover hazard along the last part of the driven path.
#include <memory>
#include <optional>
#include <vector>

#include "core/terrain/global_terrain_map.hpp"
#include "core/terrain/terrain_map.hpp"
#include "core/trav/global_trav_map.hpp"
#include "core/trav/rollover.hpp"
#include "core/trav/trav_config.hpp"
#include "core/trav/trav_layer.hpp"
#include "tools/sim/sequence_file.hpp"

namespace terrastat::sim {

struct ReplayOptions {
  TerrainMapConfig local;
  GlobalMapConfig global;  // terrain resolution; the traversability map uses block_cells x
  TravConfig trav;
  RolloverConfig rollover;
  double rollover_path_m = 25.0;  // evaluate the last this-many metres of the drive
};

struct ReplayResult {
  std::unique_ptr<GlobalTerrainMap> global;
  std::unique_ptr<GlobalTravMap> global_trav;
  std::optional<TravLayer> final_layer;  // the local traversability grid at the end
  std::vector<PathPose> path;            // where rollover was evaluated
  std::vector<RollResult> roll;
  PathRollResult path_roll;
  IngestCounts counts;
  std::size_t batches = 0;
};

ReplayResult replay(const Sequence& seq, const ReplayOptions& options);

}  // namespace terrastat::sim
