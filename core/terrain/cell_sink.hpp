#pragma once
// Where a local map hands the moments a cell gathered before the cell is recycled
// (the global terrain map, or a test's recorder).
#include "core/terrain/cell_stats.hpp"
#include "core/terrain/ring_window.hpp"

namespace terrastat {

class CellSink {
 public:
  CellSink() = default;
  CellSink(const CellSink&) = default;
  CellSink& operator=(const CellSink&) = default;
  CellSink(CellSink&&) = default;
  CellSink& operator=(CellSink&&) = default;
  virtual ~CellSink() = default;
  // Called only for non-empty cells. Must not allocate or block: it runs on the map task.
  virtual void absorb(CellIndex cell, const CellStats& stats) noexcept = 0;
};

}  // namespace terrastat
