#pragma once
// Where the local traversability grid hands a cell's last result before the cell scrolls
// out (the global traversability map, or a test's recorder).
#include "core/terrain/ring_window.hpp"
#include "core/trav/grid/trav_cell.hpp"

namespace terrastat {

class TravSink {
 public:
  TravSink() = default;
  TravSink(const TravSink&) = default;
  TravSink& operator=(const TravSink&) = default;
  TravSink(TravSink&&) = default;
  TravSink& operator=(TravSink&&) = default;
  virtual ~TravSink() = default;
  // Called only for known cells. Must not allocate or block: it runs on the map task.
  virtual void absorb(CellIndex cell, const TravCell& result) noexcept = 0;
};

}  // namespace terrastat
