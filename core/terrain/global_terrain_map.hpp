#pragma once
// A dense global terrain map over a fixed extent (paper §3.3, eq. 11; paper-notes §3),
// allocated once. Eq. 11 as printed is garbled; pooling the moments is exact, and because
// the local map hands a cell over exactly once (when it is recycled), every return enters
// the global map exactly once. Cells outside the extent are counted, not kept: the
// product's unbounded map is TiledTerrainMap (global_terrain_map_tiled.hpp); this dense
// form is a window of it (TiledTerrainMap::to_dense) for the renderers and the single-file
// format (save_terrain_map / load_terrain_map). Thread role: one thread; no I/O.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/terrain/cell_sink.hpp"

namespace terrastat {

struct GlobalMapConfig {
  double extent_x_m = 400.0;
  double extent_y_m = 400.0;
  double resolution_m = 0.2;  // must equal the local map's
  double center_x_m = 0.0;    // map-frame centre of the extent
  double center_y_m = 0.0;
};

// Upper bound on cells of any global map (also what a loaded file may claim): 2^24 cells
// of 32 bytes is 512 MiB.
inline constexpr std::uint64_t kMaxGlobalCells = std::uint64_t{1} << 24;

const char* check_config(const GlobalMapConfig& c) noexcept;

// The cell grid a map covers: cells origin.x .. origin.x + nx - 1 (and y alike).
struct GridSpec {
  CellIndex origin;
  std::int32_t nx = 0;
  std::int32_t ny = 0;
  double resolution_m = 0.0;
};
// The grid of a configuration. Throws std::invalid_argument when check_config fails.
GridSpec grid_spec(const GlobalMapConfig& c);

class GlobalTerrainMap final : public CellSink {
 public:
  // Throws std::invalid_argument (initialisation only) when check_config fails.
  explicit GlobalTerrainMap(const GlobalMapConfig& config);
  // An empty map of an explicit grid (used when loading a file). Throws on a bad grid.
  explicit GlobalTerrainMap(const GridSpec& grid);

  void absorb(CellIndex cell, const CellStats& stats) noexcept override;

  [[nodiscard]] bool contains(CellIndex g) const noexcept {
    return g.x >= origin_.x && g.x - origin_.x < nx_ && g.y >= origin_.y && g.y - origin_.y < ny_;
  }
  [[nodiscard]] const CellStats* find(CellIndex g) const noexcept {
    return contains(g) ? &cells_[index(g)] : nullptr;
  }
  [[nodiscard]] CellIndex origin() const noexcept { return origin_; }
  [[nodiscard]] std::int32_t nx() const noexcept { return nx_; }
  [[nodiscard]] std::int32_t ny() const noexcept { return ny_; }
  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  [[nodiscard]] GridSpec grid() const noexcept { return GridSpec{origin_, nx_, ny_, resolution_}; }
  // Row-major from the origin (index = (y - origin.y) * nx + (x - origin.x)).
  [[nodiscard]] std::span<const CellStats> cells() const noexcept { return cells_; }
  [[nodiscard]] std::span<CellStats> mutable_cells() noexcept { return cells_; }
  [[nodiscard]] std::uint64_t absorbed() const noexcept { return absorbed_; }
  [[nodiscard]] std::uint64_t dropped_outside() const noexcept { return dropped_outside_; }

 private:
  [[nodiscard]] std::size_t index(CellIndex g) const noexcept {
    return static_cast<std::size_t>(g.y - origin_.y) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(g.x - origin_.x);
  }

  CellIndex origin_;
  std::int32_t nx_;
  std::int32_t ny_;
  double resolution_;
  std::vector<CellStats> cells_;
  std::uint64_t absorbed_ = 0;
  std::uint64_t dropped_outside_ = 0;
};

}  // namespace terrastat
