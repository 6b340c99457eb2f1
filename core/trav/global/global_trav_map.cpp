#include "core/trav/global/global_trav_map.hpp"

#include <cmath>
#include <stdexcept>

namespace terrastat {
namespace {

GridSpec checked(const GridSpec& g) {
  if (g.nx <= 0 || g.ny <= 0 ||
      static_cast<std::uint64_t>(g.nx) * static_cast<std::uint64_t>(g.ny) > kMaxGlobalCells ||
      !(g.resolution_m > 0.0) || !std::isfinite(g.resolution_m)) {
    throw std::invalid_argument("global traversability map: bad grid");
  }
  return g;
}

double checked_floor(double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument("global traversability map: min_variance must be positive");
  }
  return v;
}

}  // namespace

GlobalTravMap::GlobalTravMap(const GlobalMapConfig& config, double min_variance)
    : GlobalTravMap(grid_spec(config), min_variance) {}

GlobalTravMap::GlobalTravMap(const GridSpec& grid, double min_variance)
    : grid_(checked(grid)),
      min_variance_(checked_floor(min_variance)),
      cells_(static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny)) {}

void GlobalTravMap::absorb(CellIndex cell, const TravCell& result) noexcept {
  if (!result.known()) {
    ++dropped_unknown_;
    return;
  }
  fuse(cell, static_cast<double>(result.p_obstacle), static_cast<double>(result.sigma2_m2));
}

void GlobalTravMap::fuse(CellIndex cell, double tau, double variance) noexcept {
  if (!contains(cell)) {
    ++dropped_outside_;
    return;
  }
  if (!fusable_visit(tau, variance)) {
    ++dropped_invalid_;
    return;
  }
  fuse_visit(cells_[index(cell)], tau, variance > min_variance_ ? variance : min_variance_);
  ++fused_;
}

}  // namespace terrastat
