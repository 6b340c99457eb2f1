#pragma once
// The input the encoder reads each cycle: a view of a traversability snapshot. Plain spans
// and numbers so that the firmware's published snapshot (a fixed POD) adapts to it without
// a copy, and tests build it from a TravLayer (test/cancost/trav_snapshot.hpp). Borrowed:
// the encoder reads the spans during plan() only and keeps no pointer to them.
#include <cstdint>
#include <span>

#include "core/common/time.hpp"

namespace terrastat::cancost {

enum class CellClass : std::uint8_t { unknown = 0, cost = 1, lethal = 2 };

// How cells are stored in the spans.
enum class SnapshotLayout : std::uint8_t {
  ring,       // cell g at ((g.y mod ny) * nx + (g.x mod nx)): TravLayer's slots as they are
  row_major,  // cell g at ((g.y - origin_y) * nx + (g.x - origin_x))
};

struct CostSnapshot {
  std::span<const float> p_obstacle;  // P(O) per cell, nx * ny; read where class is cost
  std::span<const CellClass> cls;     // nx * ny
  std::int32_t nx = 0;
  std::int32_t ny = 0;
  std::int32_t origin_x = 0;  // global index of the window's minimum-x, minimum-y cell
  std::int32_t origin_y = 0;
  double resolution_m = 0.0;  // cell g covers [g.x * res, (g.x + 1) * res) in the map frame
  SnapshotLayout layout = SnapshotLayout::ring;
  double vehicle_x_m = 0.0;  // vehicle pose in the map frame (ENU) at stamp
  double vehicle_y_m = 0.0;
  double vehicle_yaw_rad = 0.0;  // from map +x (east), counter-clockwise
  TimeNs stamp_vehicle_ns = 0;   // the vehicle controller's time base (docs/can-protocol.md)
};

}  // namespace terrastat::cancost
