#include "core/terrain/ring_window.hpp"

namespace terrastat {

RingWindow::RingWindow(std::int32_t nx, std::int32_t ny, CellIndex origin) noexcept
    : nx_(nx),
      ny_(ny),
      origin_(origin),
      slot_origin_{floor_mod(origin.x, nx), floor_mod(origin.y, ny)} {}

CellIndex RingWindow::cell_at_slot(std::size_t slot) const noexcept {
  const auto sx = static_cast<std::int32_t>(slot % static_cast<std::size_t>(nx_));
  const auto sy = static_cast<std::int32_t>(slot / static_cast<std::size_t>(nx_));
  // Local offset from the origin's slot, wrapped into [0, n).
  const std::int32_t lx = sx - slot_origin_.x + (sx < slot_origin_.x ? nx_ : 0);
  const std::int32_t ly = sy - slot_origin_.y + (sy < slot_origin_.y ? ny_ : 0);
  return CellIndex{origin_.x + lx, origin_.y + ly};
}

}  // namespace terrastat
