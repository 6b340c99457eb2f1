#pragma once
// Small terrain maps with known contents for the traversability tests.
#include <cstdint>

#include "core/terrain/terrain_map.hpp"
#include "core/trav/grid/trav_config.hpp"

namespace terrastat::test {

inline TerrainMapConfig small_map_config(std::int32_t cells = 40) {
  TerrainMapConfig c;
  c.cells_x = cells;
  c.cells_y = cells;
  c.resolution_m = 0.2;
  c.block_cells = 2;
  return c;
}

// The paper's printed method (eq. 13–18): the tests that check its closed forms use it
// explicitly, since the default method is the fine-grid step.
inline TravConfig paper_config() {
  TravConfig c;
  c.method = TravMethod::kPaper;
  return c;
}

// A map whose window covers cells 0 .. cells-1 (blocks 0 .. cells/2-1) in x and y.
inline TerrainMap make_map(std::int32_t cells = 40) {
  const TerrainMapConfig c = small_map_config(cells);
  return TerrainMap(c, 0.5 * cells * c.resolution_m, 0.5 * cells * c.resolution_m);
}

// Two returns at z ± s in every fine cell of coarse cell (bx, by): the coarse cell's pooled
// mean is z and its variance s², exactly. Heavy weights keep the 1/S_w floor far below s².
inline void put_block(TerrainMap& map, std::int32_t bx, std::int32_t by, double z, double s,
                      double w = 1e6) {
  const double res = map.resolution();
  for (std::int32_t j = 0; j < 2; ++j) {
    for (std::int32_t i = 0; i < 2; ++i) {
      const double x = (2 * bx + i + 0.5) * res;
      const double y = (2 * by + j + 0.5) * res;
      map.add_sample(x, y, z + s, w);
      map.add_sample(x, y, z - s, w);
    }
  }
}

// Every coarse cell of the window: height f(bx, by), spread s.
template <class F>
void fill_blocks(TerrainMap& map, F&& height, double s) {
  const RingWindow& b = map.block_window();
  for (std::int32_t ly = 0; ly < b.ny(); ++ly) {
    for (std::int32_t lx = 0; lx < b.nx(); ++lx) {
      const std::int32_t bx = b.origin().x + lx;
      const std::int32_t by = b.origin().y + ly;
      put_block(map, bx, by, height(bx, by), s);
    }
  }
}

}  // namespace terrastat::test
