#include "tools/export/map_table.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "core/trav/grid/trav_cell.hpp"

namespace terrastat::exporter {

namespace {

constexpr std::array<Column, 4> kTerrainColumns{{
    {"mean_z_m", "m"},
    {"sigma_m", "m"},
    {"returns", "count"},
    {"sum_w", "1/m^2"},
}};

constexpr std::array<Column, 5> kTravColumns{{
    {"p_obstacle", "1"},
    {"sigma_m", "m"},
    {"visits", "count"},
    {"cost", "1"},
    {"trinary", "1"},
}};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The global map's fused τ read through the project's trinary rule: P(T) = 1 − τ, as the
// fusion keeps only τ (core/trav/global/global_trav_map.hpp).
double trinary_of(const GlobalTravCell& c, double confidence) noexcept {
  TravCell t;
  t.p_obstacle = static_cast<float>(c.tau);
  t.p_flat = static_cast<float>(1.0 - c.tau);
  t.state = TravState::kKnown;
  return static_cast<double>(static_cast<std::uint8_t>(trinary(t, confidence)));
}

}  // namespace

MapTable::MapTable(const GlobalTerrainMap& map) noexcept : terrain_(&map), grid_(map.grid()) {}

MapTable::MapTable(const GlobalTravMap& map, double confidence) noexcept
    : trav_(&map), grid_(map.grid()), confidence_(confidence) {}

std::span<const Column> MapTable::columns() const noexcept {
  if (terrain_ != nullptr) {
    return kTerrainColumns;
  }
  return kTravColumns;
}

std::size_t MapTable::cells() const noexcept {
  return static_cast<std::size_t>(grid_.nx) * static_cast<std::size_t>(grid_.ny);
}

std::size_t MapTable::known_cells() const noexcept {
  std::size_t n = 0;
  for (std::size_t i = 0; i < cells(); ++i) {
    n += known(i) ? 1U : 0U;
  }
  return n;
}

bool MapTable::known(std::size_t i) const noexcept {
  return terrain_ != nullptr ? !terrain_->cells()[i].empty() : trav_->cells()[i].known();
}

double MapTable::value(std::size_t column, std::size_t i) const noexcept {
  if (!known(i)) {
    return kNaN;
  }
  if (terrain_ != nullptr) {
    const CellStats& c = terrain_->cells()[i];
    switch (column) {
      case 0:
        return c.mean();
      case 1:
        return std::sqrt(c.variance());
      case 2:
        return static_cast<double>(c.n);
      default:
        return c.sw;
    }
  }
  const GlobalTravCell& c = trav_->cells()[i];
  switch (column) {
    case 0:
    case 3:  // cost = P(O) (core/trav/grid/trav_cell.hpp traversal_cost)
      return c.tau;
    case 1:
      return std::sqrt(c.variance);
    case 2:
      return static_cast<double>(c.visits);
    default:
      return trinary_of(c, confidence_);
  }
}

CellIndex MapTable::index(std::size_t i) const noexcept {
  const auto nx = static_cast<std::size_t>(grid_.nx);
  return CellIndex{grid_.origin.x + static_cast<std::int32_t>(i % nx),
                   grid_.origin.y + static_cast<std::int32_t>(i / nx)};
}

double MapTable::centre_x_m(std::size_t i) const noexcept {
  return (static_cast<double>(index(i).x) + 0.5) * grid_.resolution_m;
}

double MapTable::centre_y_m(std::size_t i) const noexcept {
  return (static_cast<double>(index(i).y) + 0.5) * grid_.resolution_m;
}

double MapTable::point_z_m(std::size_t i) const noexcept {
  return terrain_ != nullptr ? value(0, i) : 0.0;
}

}  // namespace terrastat::exporter
