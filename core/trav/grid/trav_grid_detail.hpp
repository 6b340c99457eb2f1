#pragma once
// Slot arithmetic shared by the two files of TravGrid (trav_grid.cpp, trav_grid_chunk.cpp).
#include <array>
#include <cstddef>

#include "core/terrain/ring_window.hpp"

namespace terrastat::trav_detail {

inline std::size_t index_of(const RingWindow& w, CellIndex sxy) noexcept {
  return w.slot_of_xy(sxy);
}

// Slot coordinates of the four neighbours (east, west, north, south) of the cell stored at
// slot coordinates sxy; x = -1 where the neighbour is outside the window. Window edges in
// slot terms: the origin's slot column/row is the west/south edge, the one before it (mod n)
// the east/north edge, so no division is needed.
inline std::array<CellIndex, 4> neighbour_xy(const RingWindow& w, CellIndex sxy) noexcept {
  const CellIndex o = w.slot_xy(0, 0);
  const std::int32_t nx = w.nx();
  const std::int32_t ny = w.ny();
  const std::int32_t last_x = o.x == 0 ? nx - 1 : o.x - 1;
  const std::int32_t last_y = o.y == 0 ? ny - 1 : o.y - 1;
  const std::int32_t east = sxy.x + 1 == nx ? 0 : sxy.x + 1;
  const std::int32_t west = sxy.x == 0 ? nx - 1 : sxy.x - 1;
  const std::int32_t north = sxy.y + 1 == ny ? 0 : sxy.y + 1;
  const std::int32_t south = sxy.y == 0 ? ny - 1 : sxy.y - 1;
  return {CellIndex{sxy.x != last_x ? east : -1, sxy.y}, CellIndex{sxy.x != o.x ? west : -1, sxy.y},
          CellIndex{sxy.y != last_y ? sxy.x : -1, north},
          CellIndex{sxy.y != o.y ? sxy.x : -1, south}};
}

}  // namespace terrastat::trav_detail
