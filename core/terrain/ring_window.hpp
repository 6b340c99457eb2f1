#pragma once
// A fixed-size window over the unbounded map-frame cell grid, stored as a 2-D ring buffer
// (Kelly & Stentz's scrolling, wrapping map, paper §3.2; docs/terrain.md).
//
// A global cell g = (floor(x / res), floor(y / res)) always lives at storage slot
// (g.x mod nx, g.y mod ny): where a cell is stored depends only on which cell it is, never
// on the scroll history. Scrolling therefore moves no data; it recycles exactly the slots of
// the cells that leave, which are the slots of the cells that enter. (grid_map's start-index
// arithmetic, where the slot depends on the history, is where its wrap bugs #186/#215 live.)
#include <cstddef>
#include <cstdint>

#include "core/common/floor_div.hpp"

namespace terrastat {

struct CellIndex {
  std::int32_t x = 0;
  std::int32_t y = 0;
  friend bool operator==(CellIndex, CellIndex) = default;
};

class RingWindow {
 public:
  RingWindow(std::int32_t nx, std::int32_t ny, CellIndex origin = {}) noexcept;

  [[nodiscard]] std::int32_t nx() const noexcept { return nx_; }
  [[nodiscard]] std::int32_t ny() const noexcept { return ny_; }
  [[nodiscard]] std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);
  }
  // Global index of the window's lower-left (minimum x, minimum y) cell.
  [[nodiscard]] CellIndex origin() const noexcept { return origin_; }

  [[nodiscard]] bool contains(CellIndex g) const noexcept {
    return g.x >= origin_.x && g.x - origin_.x < nx_ && g.y >= origin_.y && g.y - origin_.y < ny_;
  }

  // Storage column and row of the cell at (lx, ly) relative to the origin, 0 <= lx < nx,
  // 0 <= ly < ny: one conditional subtraction per axis, no division.
  [[nodiscard]] CellIndex slot_xy(std::int32_t lx, std::int32_t ly) const noexcept {
    std::int32_t sx = lx + slot_origin_.x;
    std::int32_t sy = ly + slot_origin_.y;
    sx -= sx >= nx_ ? nx_ : 0;
    sy -= sy >= ny_ ? ny_ : 0;
    return CellIndex{sx, sy};
  }
  [[nodiscard]] std::size_t slot_of_xy(CellIndex s) const noexcept {
    return static_cast<std::size_t>(s.y) * static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(s.x);
  }
  // Storage slot of the cell at (lx, ly) relative to the origin.
  [[nodiscard]] std::size_t slot_local(std::int32_t lx, std::int32_t ly) const noexcept {
    return slot_of_xy(slot_xy(lx, ly));
  }
  // Storage slot of a global cell. Precondition: contains(g).
  [[nodiscard]] std::size_t slot(CellIndex g) const noexcept {
    return slot_local(g.x - origin_.x, g.y - origin_.y);
  }
  // The global cell currently stored at a slot.
  [[nodiscard]] CellIndex cell_at_slot(std::size_t slot) const noexcept;

  // Moves the origin. `leave(CellIndex g, std::size_t slot)` is called once for every cell of
  // the old window that is not in the new one, before the move; a jump of a whole window or
  // more visits every cell once. Returns the number of cells visited (at most cell_count()).
  template <class Leave>
  std::size_t move_to(CellIndex new_origin, Leave&& leave) noexcept;

 private:
  template <class Leave>
  std::size_t visit_columns(std::int32_t x_begin, std::int32_t x_end, std::int32_t y_begin,
                            std::int32_t y_end, Leave& leave) const noexcept {
    std::size_t visited = 0;
    for (std::int32_t gy = y_begin; gy < y_end; ++gy) {
      for (std::int32_t gx = x_begin; gx < x_end; ++gx) {
        const CellIndex g{gx, gy};
        leave(g, slot(g));
        ++visited;
      }
    }
    return visited;
  }

  std::int32_t nx_;
  std::int32_t ny_;
  CellIndex origin_;
  CellIndex slot_origin_;  // storage slot of the origin cell: origin mod (nx, ny)
};

template <class Leave>
std::size_t RingWindow::move_to(CellIndex o, Leave&& leave) noexcept {
  const std::int64_t dx = std::int64_t{o.x} - origin_.x;
  const std::int64_t dy = std::int64_t{o.y} - origin_.y;
  const CellIndex old = origin_;
  std::size_t visited = 0;
  if (dx >= nx_ || -dx >= nx_ || dy >= ny_ || -dy >= ny_) {
    visited = visit_columns(old.x, old.x + nx_, old.y, old.y + ny_, leave);
  } else {
    const auto ddx = static_cast<std::int32_t>(dx);
    const auto ddy = static_cast<std::int32_t>(dy);
    // Columns that leave, over every row of the old window.
    const std::int32_t cx0 = ddx > 0 ? old.x : old.x + nx_ + ddx;
    const std::int32_t cx1 = ddx > 0 ? old.x + ddx : old.x + nx_;
    visited += visit_columns(cx0, cx1, old.y, old.y + ny_, leave);
    // Rows that leave, over the columns that stay (the others were visited above).
    const std::int32_t kx0 = ddx > 0 ? old.x + ddx : old.x;
    const std::int32_t kx1 = ddx > 0 ? old.x + nx_ : old.x + nx_ + ddx;
    const std::int32_t ry0 = ddy > 0 ? old.y : old.y + ny_ + ddy;
    const std::int32_t ry1 = ddy > 0 ? old.y + ddy : old.y + ny_;
    visited += visit_columns(kx0, kx1, ry0, ry1, leave);
  }
  origin_ = o;
  slot_origin_ = CellIndex{floor_mod(o.x, nx_), floor_mod(o.y, ny_)};
  return visited;
}

}  // namespace terrastat
