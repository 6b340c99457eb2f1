#pragma once
// What one traversability update did (both detectors).
#include <cstddef>

namespace terrastat {

struct TravUpdateStats {
  std::size_t blocks_changed = 0;     // blocks reported by the terrain map and re-pooled
  std::size_t cells_computed = 0;     // step hazards evaluated
  std::size_t cells_recycled = 0;     // cells that scrolled out
  std::size_t cells_handed_over = 0;  // of those, known cells given to the sink
};

}  // namespace terrastat
