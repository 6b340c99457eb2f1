#pragma once
// Baseline 1 (paper §4.2.2): a GESTALT-style heuristic step hazard. For each traversability
// cell, the patch is its own fine terrain cells plus a margin of fine cells around them; the
// step is the largest height difference between any two cells of the patch with data
// (max − min of their means), and the cell is an obstacle when it reaches Δz_max. No data
// quality enters: P(O) is 1 or 0 and σ² is 0. Writes the common TravCell output.
#include <cstdint>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_layer.hpp"

namespace terrastat {

struct GestaltConfig {
  double dz_max_m = 0.35;
  std::int32_t margin_cells = 1;  // fine cells around the block: 4 × 4 = 0.8 m by default
  std::uint32_t min_returns = 1;  // per fine cell
  std::uint32_t min_cells = 2;    // fine cells with data in the patch, else unknown
};

const char* check_config(const GestaltConfig& c) noexcept;

class GestaltAnalysis {
 public:
  // Throws std::invalid_argument (initialisation only) when check_config fails.
  GestaltAnalysis(const TerrainMap& map, const GestaltConfig& config);
  // Recomputes every cell; allocates nothing.
  void run(const TerrainMap& map) noexcept;
  [[nodiscard]] const TravLayer& layer() const noexcept { return layer_; }

 private:
  TravCell cell(const TerrainMap& map, CellIndex block) const noexcept;
  GestaltConfig config_;
  std::int32_t block_cells_;
  TravLayer layer_;
};

}  // namespace terrastat
