#include "pipeline/global_stage.hpp"

namespace terrastat::pipeline {

GlobalMapConfig trav_extent(const GlobalMapConfig& terrain, double trav_resolution_m) noexcept {
  GlobalMapConfig g = terrain;
  g.resolution_m = trav_resolution_m;
  return g;
}

GlobalStage::GlobalStage(const GlobalMapConfig& terrain, double trav_resolution_m)
    : terrain_(std::make_unique<GlobalTerrainMap>(terrain)),
      trav_(std::make_unique<GlobalTravMap>(trav_extent(terrain, trav_resolution_m))) {}

std::size_t GlobalStage::drain(CellRing& cells, TravRing& trav, std::size_t max_items) noexcept {
  std::size_t n = 0;
  CellHandover c;
  for (std::size_t i = 0; i < max_items && cells.pop(c); ++i) {
    terrain_->absorb(c.cell, c.stats);
    ++n;
  }
  counters_.cells += n;
  std::size_t m = 0;
  TravHandover t;
  for (std::size_t i = 0; i < max_items && trav.pop(t); ++i) {
    trav_->absorb(t.cell, t.result);
    ++m;
  }
  counters_.trav_cells += m;
  ++counters_.drains;
  return n + m;
}

void GlobalStage::drain_all(CellRing& cells, TravRing& trav) noexcept {
  // Bounded: each pass absorbs at least one item or ends, and the producers are stopped.
  while (drain(cells, trav, kCellRingCapacity) != 0) {
  }
}

}  // namespace terrastat::pipeline
