#include "core/trav/global/global_trav_map_tiled.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/terrain/tile_grid_impl.hpp"

namespace terrastat {

template class TileGrid<TravTileTraits>;

namespace {

double checked_min_variance(double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument("global traversability map: min_variance must be positive");
  }
  return v;
}

std::string window_problem(const GridSpec& w, double resolution, std::uint64_t budget_mib) {
  if (w.nx <= 0 || w.ny <= 0 || w.resolution_m != resolution) {
    return "global traversability map: the window must have cells and the map's resolution";
  }
  const std::uint64_t cells = std::uint64_t(w.nx) * std::uint64_t(w.ny);
  const std::uint64_t mib = (cells * sizeof(GlobalTravCell) + (1U << 20U) - 1) >> 20U;
  if (cells > kMaxGlobalCells || mib > budget_mib) {
    std::ostringstream os;
    os << "global traversability map: a dense window of " << w.nx << " x " << w.ny
       << " cells needs " << mib << " MiB, the limit is "
       << std::min<std::uint64_t>(budget_mib, 384) << " MiB";
    return os.str();
  }
  return {};
}

}  // namespace

TiledMapConfig default_tiled_trav_config() noexcept {
  TiledMapConfig c;
  c.resolution_m = 0.4;
  c.tile_cells = 128;
  c.memory_budget_mib = 64;
  return c;
}

TiledTravMap::TiledTravMap(const TiledMapConfig& config, TileStore* store, double min_variance)
    : grid_(config, store, "global traversability map"),
      min_variance_(checked_min_variance(min_variance)) {}

void TiledTravMap::absorb(CellIndex cell, const TravCell& result) noexcept {
  if (!result.known()) {
    ++dropped_unknown_;
    return;
  }
  fuse(cell, static_cast<double>(result.p_obstacle), static_cast<double>(result.sigma2_m2));
}

void TiledTravMap::fuse(CellIndex cell, double tau, double variance) noexcept {
  if (!fusable_visit(tau, variance)) {
    grid_.count_drop(TileDrop::kInvalid);
    return;
  }
  GlobalTravCell* c = grid_.cell_for_update(cell);
  if (c == nullptr) {
    return;  // counted by cause in the grid
  }
  fuse_visit(*c, tau, variance > min_variance_ ? variance : min_variance_);
  ++fused_;
}

std::unique_ptr<GlobalTravMap> TiledTravMap::to_dense(const GridSpec& window,
                                                      std::uint64_t budget_mib,
                                                      std::string& error) {
  error = window_problem(window, grid_.config().resolution_m, budget_mib);
  if (!error.empty()) {
    return nullptr;
  }
  auto out = std::make_unique<GlobalTravMap>(window, min_variance_);
  const std::int64_t n = grid_.config().tile_cells;
  const auto dst = out->mutable_cells();
  const auto box = [&](TileKey k, std::int64_t& x0, std::int64_t& y0) {
    x0 = std::int64_t{k.tx} * n - window.origin.x;
    y0 = std::int64_t{k.ty} * n - window.origin.y;
    return x0 < window.nx && y0 < window.ny && x0 + n > 0 && y0 + n > 0;
  };
  const std::uint64_t skipped = grid_.visit_tiles(
      [&](TileKey k, std::span<const GlobalTravCell> tile) {
        std::int64_t x0 = 0, y0 = 0;
        box(k, x0, y0);
        for (std::int64_t y = std::max<std::int64_t>(0, y0);
             y < std::min<std::int64_t>(window.ny, y0 + n); ++y) {
          for (std::int64_t x = std::max<std::int64_t>(0, x0);
               x < std::min<std::int64_t>(window.nx, x0 + n); ++x) {
            dst[static_cast<std::size_t>(y * window.nx + x)] =
                tile[static_cast<std::size_t>((y - y0) * n + (x - x0))];
          }
        }
      },
      [&](TileKey k) {
        std::int64_t x0 = 0, y0 = 0;
        return box(k, x0, y0);
      });
  if (skipped != 0) {
    error =
        "global traversability map: " + std::to_string(skipped) + " stored tiles could not be read";
    return nullptr;
  }
  return out;
}

}  // namespace terrastat
