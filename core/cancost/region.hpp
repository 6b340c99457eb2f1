#pragma once
// The region of interest: nx x ny cells in the vehicle frame (x forward, y left), oriented
// with the vehicle, placed in the map frame each cycle from the vehicle pose. Cell (i, j),
// index k = j * nx + i, has its centre at vehicle-frame
//   (near_x + (i + 0.5) res, right_y + (j + 0.5) res),
// i.e. rows run forward and row 0 is the vehicle's right edge. The placement is quantised
// exactly as the header carries it (origin 0.01 m, heading 2 pi / 65536, resolution 1 mm)
// and the encoder samples at the quantised placement, so the receiver's geometry is the
// sampled one to the bit. Pure functions, no allocation.
#include <cstdint>

#include "core/cancost/can_output_config.hpp"
#include "core/cancost/cost_snapshot.hpp"
#include "core/cancost/wire/cell_code.hpp"

namespace terrastat::cancost {

struct RegionGeometry {
  std::int32_t nx = 0;
  std::int32_t ny = 0;
  std::uint16_t resolution_mm = 400;
  double near_x_m = 0.0;     // vehicle-frame x of the region's near edge (-roi_behind_m)
  double right_y_m = -10.0;  // vehicle-frame y of the region's right edge (-width / 2)
  [[nodiscard]] double resolution_m() const noexcept { return resolution_mm * 1e-3; }
  [[nodiscard]] std::uint32_t cell_count() const noexcept {
    return static_cast<std::uint32_t>(nx) * static_cast<std::uint32_t>(ny);
  }
};

RegionGeometry region_geometry(const CanOutputConfig& c) noexcept;

// The header's quantised placement.
struct RegionPlacement {
  std::int32_t origin_x_cm = 0;  // map-frame corner: vehicle-frame (near_x, right_y)
  std::int32_t origin_y_cm = 0;
  std::uint16_t heading_raw = 0;  // vehicle yaw, 2 pi / 65536 rad, from map +x CCW
  std::int32_t vehicle_x_cm = 0;
  std::int32_t vehicle_y_cm = 0;
};

RegionPlacement place_region(const RegionGeometry& g, double vehicle_x_m, double vehicle_y_m,
                             double yaw_rad) noexcept;

// Map-frame centre of cell (i, j) under a placement (what a receiver computes).
void cell_centre_map(const RegionPlacement& p, double resolution_m, std::int32_t i, std::int32_t j,
                     double& x_m, double& y_m) noexcept;

// Samples every region cell from the snapshot (nearest cell of the snapshot's grid to the
// region cell's centre; outside the snapshot: unknown) into codes[0 .. g.cell_count()).
// Returns the number of cells whose value was refused (non-finite or out-of-range P(O)).
std::uint32_t sample_region(const RegionGeometry& g, const RegionPlacement& p,
                            const CostSnapshot& s, const CodeScale& scale,
                            std::uint8_t* codes) noexcept;

}  // namespace terrastat::cancost
