#pragma once
// [global_tiles] of terrastat.toml: the capacities of the two tiled global maps
// (core/terrain/tile_grid.hpp). The resolutions are not keys: the terrain tiles use
// terrain_map.resolution_m, the traversability tiles that times terrain_map.block_cells.
//
//   [global_tiles]
//   terrain_tile_cells = 256          # power of two, 8..4096 (51.2 m at 0.2 m)
//   terrain_pool_tiles = 64           # tiles in RAM (2 MiB each at 256 cells)
//   terrain_max_tiles = 65536         # tiles known in all (RAM: ~56 B each + manifest 32 B)
//   terrain_memory_budget_mib = 256   # checked before allocating: "needs N MiB"
//   trav_tile_cells = 128             # 51.2 m at 0.4 m, 384 KiB each
//   trav_pool_tiles = 64
//   trav_max_tiles = 65536
//   trav_memory_budget_mib = 64
//   checkpoint_period_s = 10.0        # terrastatd's worker checkpoints both maps this often
#include <string>

#include "core/terrain/terrain_map.hpp"
#include "core/terrain/tile_grid.hpp"

namespace terrastat::config {

struct GlobalTilesConfig {
  TiledMapConfig terrain;
  TiledMapConfig trav;
  double checkpoint_period_s = 10.0;  // s; 0: only the final checkpoint at shutdown
  GlobalTilesConfig();
};

// Sets the resolutions from the local map and checks both maps (shape, and memory against
// each budget); empty on success, else the reason naming the map and the key.
std::string resolve_global_tiles(GlobalTilesConfig& c, const TerrainMapConfig& local);

}  // namespace terrastat::config
