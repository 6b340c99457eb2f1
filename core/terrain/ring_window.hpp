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

  // As move_to, but the leaving cells come as rectangles that are contiguous in storage
  // along x: `leave_rect(CellIndex g, CellIndex slot_xy, std::int32_t cols, std::int32_t
  // rows)` for the cells g + (i, j), stored at slot_xy + (i, j), 0 <= i < cols, 0 <= j < rows
  // (row j of a rectangle starts nx slots after row j - 1). At most eight rectangles per move
  // (the leaving columns and the leaving rows, each cut where the storage wraps), so the
  // caller's per-move work (change marks) is per rectangle and its per-row work is a memset.
  template <class LeaveRect>
  std::size_t move_to_rects(CellIndex new_origin, LeaveRect&& leave_rect) noexcept;

  // Sets the origin without visiting anything: for a window whose slots the caller clears
  // by other means (TerrainMap's block window, which follows its cell window).
  void reset_origin(CellIndex new_origin) noexcept {
    origin_ = new_origin;
    slot_origin_ = CellIndex{floor_mod(new_origin.x, nx_), floor_mod(new_origin.y, ny_)};
  }

 private:
  // Calls v(x_begin, x_end, y_begin, y_end) for the (at most two, disjoint) ranges of global
  // cells of the current window that a move to `o` leaves out; returns the cells in them.
  template <class Ranges>
  std::size_t leaving_ranges(CellIndex o, Ranges&& v) const noexcept;

  // The cells [x_begin, x_end) x [y_begin, y_end) of the current window, row by row, each
  // row as one or two storage runs: leave(g, slot) per cell. No division: the slot of a
  // row's first cell is the local offset plus the origin's slot, less n if it passed the end.
  template <class Leave>
  void visit_cells(std::int32_t x_begin, std::int32_t x_end, std::int32_t y_begin,
                   std::int32_t y_end, Leave& leave) const noexcept {
    const std::int32_t len = x_end - x_begin;
    for (std::int32_t gy = y_begin; gy < y_end; ++gy) {
      const CellIndex s = slot_xy(x_begin - origin_.x, gy - origin_.y);
      const std::int32_t first = len < nx_ - s.x ? len : nx_ - s.x;
      std::size_t slot = slot_of_xy(s);
      for (std::int32_t i = 0; i < len; ++i, ++slot) {
        slot -= i == first ? static_cast<std::size_t>(nx_) : 0U;  // wrapped to column 0
        leave(CellIndex{x_begin + i, gy}, slot);
      }
    }
  }

  // The same cells as storage rectangles (see move_to_rects).
  template <class LeaveRect>
  void visit_rects(std::int32_t x_begin, std::int32_t x_end, std::int32_t y_begin,
                   std::int32_t y_end, LeaveRect& leave_rect) const noexcept {
    const std::int32_t cols = x_end - x_begin;
    const std::int32_t rows = y_end - y_begin;
    const CellIndex s = slot_xy(x_begin - origin_.x, y_begin - origin_.y);
    const std::int32_t c0 = cols < nx_ - s.x ? cols : nx_ - s.x;
    const std::int32_t r0 = rows < ny_ - s.y ? rows : ny_ - s.y;
    leave_rect(CellIndex{x_begin, y_begin}, s, c0, r0);
    if (c0 < cols) {
      leave_rect(CellIndex{x_begin + c0, y_begin}, CellIndex{0, s.y}, cols - c0, r0);
    }
    if (r0 < rows) {
      leave_rect(CellIndex{x_begin, y_begin + r0}, CellIndex{s.x, 0}, c0, rows - r0);
      if (c0 < cols) {
        leave_rect(CellIndex{x_begin + c0, y_begin + r0}, CellIndex{0, 0}, cols - c0, rows - r0);
      }
    }
  }

  std::int32_t nx_;
  std::int32_t ny_;
  CellIndex origin_;
  CellIndex slot_origin_;  // storage slot of the origin cell: origin mod (nx, ny)
};

template <class Ranges>
std::size_t RingWindow::leaving_ranges(CellIndex o, Ranges&& v) const noexcept {
  const std::int64_t dx = std::int64_t{o.x} - origin_.x;
  const std::int64_t dy = std::int64_t{o.y} - origin_.y;
  const CellIndex old = origin_;
  if (dx >= nx_ || -dx >= nx_ || dy >= ny_ || -dy >= ny_) {
    v(old.x, old.x + nx_, old.y, old.y + ny_);
    return cell_count();
  }
  const auto ddx = static_cast<std::int32_t>(dx);
  const auto ddy = static_cast<std::int32_t>(dy);
  std::size_t cells = 0;
  // Columns that leave, over every row of the old window.
  if (ddx != 0) {
    const std::int32_t cx0 = ddx > 0 ? old.x : old.x + nx_ + ddx;
    const std::int32_t cx1 = ddx > 0 ? old.x + ddx : old.x + nx_;
    v(cx0, cx1, old.y, old.y + ny_);
    cells += static_cast<std::size_t>(cx1 - cx0) * static_cast<std::size_t>(ny_);
  }
  // Rows that leave, over the columns that stay (the others were visited above).
  const std::int32_t kx0 = ddx > 0 ? old.x + ddx : old.x;
  const std::int32_t kx1 = ddx > 0 ? old.x + nx_ : old.x + nx_ + ddx;
  if (ddy != 0 && kx1 > kx0) {
    const std::int32_t ry0 = ddy > 0 ? old.y : old.y + ny_ + ddy;
    const std::int32_t ry1 = ddy > 0 ? old.y + ddy : old.y + ny_;
    v(kx0, kx1, ry0, ry1);
    cells += static_cast<std::size_t>(kx1 - kx0) * static_cast<std::size_t>(ry1 - ry0);
  }
  return cells;
}

template <class LeaveRect>
std::size_t RingWindow::move_to_rects(CellIndex o, LeaveRect&& leave_rect) noexcept {
  const std::size_t visited =
      leaving_ranges(o, [&](std::int32_t x0, std::int32_t x1, std::int32_t y0, std::int32_t y1) {
        visit_rects(x0, x1, y0, y1, leave_rect);
      });
  reset_origin(o);
  return visited;
}

template <class Leave>
std::size_t RingWindow::move_to(CellIndex o, Leave&& leave) noexcept {
  const std::size_t visited =
      leaving_ranges(o, [&](std::int32_t x0, std::int32_t x1, std::int32_t y0, std::int32_t y1) {
        visit_cells(x0, x1, y0, y1, leave);
      });
  reset_origin(o);
  return visited;
}

}  // namespace terrastat
