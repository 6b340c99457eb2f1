#include "config/global_map_config.hpp"

#include <cstdint>
#include <limits>
#include <set>
#include <string_view>

#include "config/global_map_config_toml.hpp"
#include "core/terrain/map_file.hpp"
#include "core/trav/global/global_trav_map.hpp"
#include "core/trav/global/global_trav_map_tiled.hpp"

namespace terrastat::config {
namespace {

constexpr std::string_view kSection = "global_tiles";

template <class T>
bool read_int(const toml::table& t, std::string_view key, T& out, std::string& err) {
  const toml::node* n = t.get(key);
  if (n == nullptr) {
    return true;
  }
  const auto v = n->value<std::int64_t>();
  if (!v || *v < 0 || static_cast<std::uint64_t>(*v) > std::numeric_limits<T>::max()) {
    err = "[global_tiles] " + std::string(key) + " has the wrong type or range";
    return false;
  }
  out = static_cast<T>(*v);
  return true;
}

bool read_map(const toml::table& t, std::string_view prefix, TiledMapConfig& c, std::string& err) {
  const std::string p(prefix);
  return read_int(t, p + "_tile_cells", c.tile_cells, err) &&
         read_int(t, p + "_pool_tiles", c.pool_tiles, err) &&
         read_int(t, p + "_max_tiles", c.max_tiles, err) &&
         read_int(t, p + "_memory_budget_mib", c.memory_budget_mib, err);
}

}  // namespace

GlobalTilesConfig::GlobalTilesConfig() : trav(default_tiled_trav_config()) {}

std::string read_global_tiles(const toml::table& root, GlobalTilesConfig& out) {
  const toml::node* n = root.get(kSection);
  if (n == nullptr) {
    return {};
  }
  const toml::table* t = n->as_table();
  if (t == nullptr) {
    return "[global_tiles] is not a table";
  }
  static const std::set<std::string_view> keys = {
      "terrain_tile_cells", "terrain_pool_tiles", "terrain_max_tiles", "terrain_memory_budget_mib",
      "trav_tile_cells",    "trav_pool_tiles",    "trav_max_tiles",    "trav_memory_budget_mib",
      "checkpoint_period_s"};
  for (const auto& [k, v] : *t) {
    if (keys.count(k.str()) == 0) {
      return "[global_tiles] unknown key '" + std::string(k.str()) + "'";
    }
  }
  std::string err;
  if (!read_map(*t, "terrain", out.terrain, err) || !read_map(*t, "trav", out.trav, err)) {
    return err;
  }
  if (const toml::node* p = t->get("checkpoint_period_s")) {
    const auto v = p->value<double>();
    if (!v || !(*v >= 0.0 && *v <= 86400.0)) {
      return "[global_tiles] checkpoint_period_s must be a number of seconds in 0..86400";
    }
    out.checkpoint_period_s = *v;
  }
  return {};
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
