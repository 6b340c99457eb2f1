#include "core/terrain/global_terrain_map_tiled.hpp"

#include <cmath>
#include <sstream>

#include "core/terrain/tile_grid_impl.hpp"

namespace terrastat {

template class TileGrid<TerrainTileTraits>;

namespace {

// Cells of `window` that `tile` covers, as a half-open box in window-local cells.
struct Overlap {
  std::int64_t x0, y0, x1, y1;
  [[nodiscard]] bool empty() const noexcept { return x0 >= x1 || y0 >= y1; }
};

Overlap overlap(const GridSpec& w, TileKey k, std::int32_t n) noexcept {
  const std::int64_t tx0 = std::int64_t{k.tx} * n - w.origin.x;
  const std::int64_t ty0 = std::int64_t{k.ty} * n - w.origin.y;
  return Overlap{std::max<std::int64_t>(0, tx0), std::max<std::int64_t>(0, ty0),
                 std::min<std::int64_t>(w.nx, tx0 + n), std::min<std::int64_t>(w.ny, ty0 + n)};
}

std::string window_problem(const GridSpec& w, double resolution, std::uint64_t budget_mib) {
  std::ostringstream os;
  if (w.nx <= 0 || w.ny <= 0 || w.resolution_m != resolution) {
    return "global terrain map: the window must have cells and the map's resolution";
  }
  const std::uint64_t cells = std::uint64_t(w.nx) * std::uint64_t(w.ny);
  const std::uint64_t mib = (cells * sizeof(CellStats) + (1U << 20U) - 1) >> 20U;
  if (cells > kMaxGlobalCells || mib > budget_mib) {
    os << "global terrain map: a dense window of " << w.nx << " x " << w.ny << " cells needs "
       << mib << " MiB, the limit is " << std::min<std::uint64_t>(budget_mib, 512) << " MiB";
    return os.str();
  }
  return {};
}

}  // namespace

TiledTerrainMap::TiledTerrainMap(const TiledMapConfig& config, TileStore* store)
    : grid_(config, store, "global terrain map") {}

void TiledTerrainMap::absorb(CellIndex cell, const CellStats& stats) noexcept {
  if (!(stats.sw > 0.0) || !std::isfinite(stats.sw) || !std::isfinite(stats.swd) ||
      !std::isfinite(stats.swd2)) {
    grid_.count_drop(TileDrop::kInvalid);
    return;
  }
  CellStats* c = grid_.cell_for_update(cell);
  if (c == nullptr) {
    dropped_weight_ += stats.sw;
    return;
  }
  c->merge(stats);
  ++absorbed_;
}

std::unique_ptr<GlobalTerrainMap> TiledTerrainMap::to_dense(const GridSpec& window,
                                                            std::uint64_t budget_mib,
                                                            std::string& error) {
  error = window_problem(window, resolution(), budget_mib);
  if (!error.empty()) {
    return nullptr;
  }
  auto out = std::make_unique<GlobalTerrainMap>(window);
  const std::int32_t n = grid_.config().tile_cells;
  const auto dst = out->mutable_cells();
  const std::uint64_t skipped = grid_.visit_tiles(
      [&](TileKey k, std::span<const CellStats> tile) {
        const Overlap o = overlap(window, k, n);
        const std::int64_t tx0 = std::int64_t{k.tx} * n - window.origin.x;
        const std::int64_t ty0 = std::int64_t{k.ty} * n - window.origin.y;
        for (std::int64_t y = o.y0; y < o.y1; ++y) {
          for (std::int64_t x = o.x0; x < o.x1; ++x) {
            dst[static_cast<std::size_t>(y * window.nx + x)] =
                tile[static_cast<std::size_t>((y - ty0) * n + (x - tx0))];
          }
        }
      },
      [&](TileKey k) { return !overlap(window, k, n).empty(); });
  if (skipped != 0) {
    error = "global terrain map: " + std::to_string(skipped) + " stored tiles could not be read";
    return nullptr;
  }
  return out;
}

}  // namespace terrastat
