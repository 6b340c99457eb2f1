#include "core/terrain/global_terrain_map.hpp"

#include <cmath>
#include <stdexcept>

namespace terrastat {
GridSpec grid_spec(const GlobalMapConfig& c) {
  if (const char* why = check_config(c)) {
    throw std::invalid_argument(why);
  }
  const auto nx = static_cast<std::int32_t>(std::ceil(c.extent_x_m / c.resolution_m));
  const auto ny = static_cast<std::int32_t>(std::ceil(c.extent_y_m / c.resolution_m));
  const auto ox = static_cast<std::int32_t>(std::floor(c.center_x_m / c.resolution_m)) - nx / 2;
  const auto oy = static_cast<std::int32_t>(std::floor(c.center_y_m / c.resolution_m)) - ny / 2;
  return GridSpec{CellIndex{ox, oy}, nx, ny, c.resolution_m};
}

const char* check_config(const GlobalMapConfig& c) noexcept {
  if (!(c.resolution_m > 0.0) || !std::isfinite(c.resolution_m)) {
    return "global map: resolution_m must be a positive number of metres";
  }
  if (!(c.extent_x_m > 0.0 && c.extent_y_m > 0.0) || !std::isfinite(c.extent_x_m) ||
      !std::isfinite(c.extent_y_m) || !std::isfinite(c.center_x_m) ||
      !std::isfinite(c.center_y_m)) {
    return "global map: extents must be positive and the centre finite";
  }
  const double cells =
      std::ceil(c.extent_x_m / c.resolution_m) * std::ceil(c.extent_y_m / c.resolution_m);
  if (cells > static_cast<double>(kMaxGlobalCells)) {
    return "global map: extent / resolution exceeds 2^24 cells";
  }
  return nullptr;
}

GlobalTerrainMap::GlobalTerrainMap(const GlobalMapConfig& config)
    : GlobalTerrainMap(grid_spec(config)) {}

GlobalTerrainMap::GlobalTerrainMap(const GridSpec& g)
    : origin_(g.origin), nx_(g.nx), ny_(g.ny), resolution_(g.resolution_m) {
  if (g.nx <= 0 || g.ny <= 0 ||
      static_cast<std::uint64_t>(g.nx) * static_cast<std::uint64_t>(g.ny) > kMaxGlobalCells ||
      !(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m)) {
    throw std::invalid_argument(
        "global map: grid must be 1..2^24 cells with a positive resolution");
  }
  cells_.resize(static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny));
}

void GlobalTerrainMap::absorb(CellIndex cell, const CellStats& stats) noexcept {
  if (!contains(cell)) {
    ++dropped_outside_;
    return;
  }
  cells_[index(cell)].merge(stats);
  ++absorbed_;
}

}  // namespace terrastat
