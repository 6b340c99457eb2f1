#pragma once
// A loaded map file seen as a table: one row per cell of its grid, one column per exported
// layer, in the units the columns name. The exporters (CSV, PCD, PLY, GeoTIFF) all read this
// one view, so every format carries the same numbers for the same cell.
//
// Terrain map (kTerrain):        mean_z_m, sigma_m, returns, sum_w
// Traversability map (kTrav..):  p_obstacle, sigma_m, visits, cost, trinary
// A cell is unknown when it holds no return (terrain) or was never visited (traversability);
// every column of an unknown cell is NaN. The traversability map file stores only what the
// global map fuses (τ = P(O), its variance, the visit count), so cost and trinary are the
// project's interpretations of that τ (core/trav/grid/trav_cell.hpp), and no other method's
// result is in it (docs/export.md).
//
// The table borrows the map (it must outlive the table). Allocates nothing; not for
// real-time paths (it is only ever used by the tools).
#include <cstddef>
#include <cstdint>
#include <span>

#include "core/terrain/global_terrain_map.hpp"
#include "core/trav/global/global_trav_map.hpp"

namespace terrastat::exporter {

struct Column {
  const char* name;  // a lower-case identifier: CSV header, PCD/PLY field, GeoTIFF band
  const char* unit;  // "m", "1" (dimensionless), "count", "1/m^2"
};

// Values of the trinary column (core/trav/grid/trav_cell.hpp Trinary): 0 = neither call holds at
// the confidence, 1 = free, 2 = obstacle. Cells never observed are NaN, not 0.
class MapTable {
 public:
  explicit MapTable(const GlobalTerrainMap& map) noexcept;
  // `confidence` ∈ (0, 1): the trinary level (TravConfig::confidence, 0.95 by default).
  MapTable(const GlobalTravMap& map, double confidence) noexcept;

  [[nodiscard]] bool is_terrain() const noexcept { return terrain_ != nullptr; }
  [[nodiscard]] const GridSpec& grid() const noexcept { return grid_; }
  [[nodiscard]] std::span<const Column> columns() const noexcept;
  // Cells in row-major order from the grid's origin: i = (y - origin.y) * nx + (x - origin.x).
  [[nodiscard]] std::size_t cells() const noexcept;
  [[nodiscard]] std::size_t known_cells() const noexcept;
  [[nodiscard]] bool known(std::size_t i) const noexcept;
  // NaN when !known(i). Precondition: column < columns().size(), i < cells().
  [[nodiscard]] double value(std::size_t column, std::size_t i) const noexcept;
  // The cell's global index and its centre in the map frame (local ENU), metres: a cell
  // (gx, gy) covers [gx·r, (gx+1)·r) × [gy·r, (gy+1)·r) (TerrainMap::cell_of).
  [[nodiscard]] CellIndex index(std::size_t i) const noexcept;
  [[nodiscard]] double centre_x_m(std::size_t i) const noexcept;
  [[nodiscard]] double centre_y_m(std::size_t i) const noexcept;
  // Elevation for a point export: the mean z of a terrain cell; 0 for a traversability cell
  // (its file holds no elevation).
  [[nodiscard]] double point_z_m(std::size_t i) const noexcept;

 private:
  const GlobalTerrainMap* terrain_ = nullptr;
  const GlobalTravMap* trav_ = nullptr;
  GridSpec grid_;
  double confidence_ = 0.95;
};

}  // namespace terrastat::exporter
