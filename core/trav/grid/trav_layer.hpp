#pragma once
// A window of traversability cells on the same ring rule as the terrain map's blocks:
// global coarse cell g is stored at slot (g mod n). Each analysis owns one.
#include <cstddef>
#include <span>
#include <vector>

#include "core/terrain/ring_window.hpp"
#include "core/trav/grid/trav_cell.hpp"

namespace terrastat {

class TravLayer {
 public:
  TravLayer(std::int32_t nx, std::int32_t ny, CellIndex origin, double resolution_m)
      : window_(nx, ny, origin), resolution_(resolution_m), cells_(window_.cell_count()) {}

  [[nodiscard]] const RingWindow& window() const noexcept { return window_; }
  [[nodiscard]] double resolution() const noexcept { return resolution_; }
  [[nodiscard]] const TravCell* find(CellIndex g) const noexcept {
    return window_.contains(g) ? &cells_[window_.slot(g)] : nullptr;
  }
  [[nodiscard]] std::span<const TravCell> slots() const noexcept { return cells_; }

  // For the analyses that fill it.
  [[nodiscard]] RingWindow& mutable_window() noexcept { return window_; }
  [[nodiscard]] std::span<TravCell> mutable_slots() noexcept { return cells_; }

 private:
  RingWindow window_;
  double resolution_;
  std::vector<TravCell> cells_;  // allocated once
};

}  // namespace terrastat
