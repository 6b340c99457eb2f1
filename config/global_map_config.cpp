#include "config/global_map_config.hpp"

#include <string>

#include "config/global_map_config_toml.hpp"
#include "config/section_reader.hpp"
#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/global/global_trav_map_tiled.hpp"

namespace terrastat::config {
namespace {

// The loader's one typed reader (section_reader.hpp): wrong types, ranges and unknown keys
// refused at their line.
void fill_map(SectionFields& f, const std::string& prefix, TiledMapConfig& c) {
  f.get(prefix + "_tile_cells", c.tile_cells);
  f.get(prefix + "_pool_tiles", c.pool_tiles);
  f.get(prefix + "_max_tiles", c.max_tiles);
  f.get(prefix + "_memory_budget_mib", c.memory_budget_mib);
}

void fill_global_tiles(SectionFields& f, void* ctx) {
  auto& out = *static_cast<GlobalTilesConfig*>(ctx);
  fill_map(f, "terrain", out.terrain);
  fill_map(f, "trav", out.trav);
  f.get("checkpoint_period_s", out.checkpoint_period_s);
  if (!(out.checkpoint_period_s >= 0.0 && out.checkpoint_period_s <= 86400.0)) {
    f.fail_key("checkpoint_period_s",
               "checkpoint_period_s must be a number of seconds in 0..86400");
  }
}

}  // namespace

GlobalTilesConfig::GlobalTilesConfig() : trav(default_tiled_trav_config()) {}

std::string read_global_tiles(const toml::table& root, GlobalTilesConfig& out) {
  std::string err;
  read_section(root, "global_tiles", "global_tiles", err, fill_global_tiles, &out);
  return err;
}

std::string resolve_global_tiles(GlobalTilesConfig& c, const TerrainMapConfig& local) {
  c.terrain.resolution_m = local.resolution_m;
  c.trav.resolution_m = local.resolution_m * local.block_cells;
  std::string why = check_tiled_config(c.terrain, "[global_tiles] terrain", sizeof(CellStats),
                                       kTerrainRecordBytes);
  if (why.empty()) {
    why =
        check_tiled_config(c.trav, "[global_tiles] trav", sizeof(GlobalTravCell), kTravRecordBytes);
  }
  return why;
}

}  // namespace terrastat::config
