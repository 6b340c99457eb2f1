#include "core/cancost/region.hpp"

#include <cmath>
#include <numbers>

#include "core/cancost/quantise.hpp"

namespace terrastat::cancost {

RegionGeometry region_geometry(const CanOutputConfig& c) noexcept {
  RegionGeometry g;
  g.nx = roi_cells_x(c);
  g.ny = roi_cells_y(c);
  g.resolution_mm = static_cast<std::uint16_t>(std::lround(c.roi_resolution_m * 1000.0));
  g.near_x_m = -c.roi_behind_m;
  g.right_y_m = -0.5 * g.ny * g.resolution_m();
  return g;
}

namespace {
double heading_rad(std::uint16_t raw) noexcept { return raw * kHeadingScaleRad; }
std::int32_t to_cm(double m) noexcept { return static_cast<std::int32_t>(std::lround(m * 100.0)); }
}  // namespace

RegionPlacement place_region(const RegionGeometry& g, double vehicle_x_m, double vehicle_y_m,
                             double yaw_rad) noexcept {
  RegionPlacement p;
  double turns = std::fmod(yaw_rad / (2.0 * std::numbers::pi), 1.0);
  turns += turns < 0.0 ? 1.0 : 0.0;
  p.heading_raw = static_cast<std::uint16_t>(std::lround(turns * 65536.0) & 0xFFFF);
  p.vehicle_x_cm = to_cm(vehicle_x_m);
  p.vehicle_y_cm = to_cm(vehicle_y_m);
  const double h = heading_rad(p.heading_raw);
  const double c = std::cos(h);
  const double s = std::sin(h);
  const double vx = p.vehicle_x_cm * 0.01;
  const double vy = p.vehicle_y_cm * 0.01;
  p.origin_x_cm = to_cm(vx + c * g.near_x_m - s * g.right_y_m);
  p.origin_y_cm = to_cm(vy + s * g.near_x_m + c * g.right_y_m);
  return p;
}

void cell_centre_map(const RegionPlacement& p, double resolution_m, std::int32_t i, std::int32_t j,
                     double& x_m, double& y_m) noexcept {
  const double h = heading_rad(p.heading_raw);
  const double c = std::cos(h);
  const double s = std::sin(h);
  const double u = (i + 0.5) * resolution_m;
  const double v = (j + 0.5) * resolution_m;
  x_m = p.origin_x_cm * 0.01 + c * u - s * v;
  y_m = p.origin_y_cm * 0.01 + s * u + c * v;
}

namespace {

// Index into the snapshot's spans of global cell (gx, gy), or -1 outside its window.
std::int64_t snapshot_index(const CostSnapshot& s, std::int64_t gx, std::int64_t gy) noexcept {
  const std::int64_t lx = gx - s.origin_x;
  const std::int64_t ly = gy - s.origin_y;
  if (lx < 0 || ly < 0 || lx >= s.nx || ly >= s.ny) {
    return -1;
  }
  if (s.layout == SnapshotLayout::row_major) {
    return ly * s.nx + lx;
  }
  const auto mod = [](std::int64_t a, std::int64_t n) { return ((a % n) + n) % n; };
  return mod(gy, s.ny) * s.nx + mod(gx, s.nx);
}

}  // namespace

std::uint32_t sample_region(const RegionGeometry& g, const RegionPlacement& p,
                            const CostSnapshot& s, const CodeScale& scale,
                            std::uint8_t* codes) noexcept {
  std::uint32_t refused = 0;
  const double h = heading_rad(p.heading_raw);
  const double c = std::cos(h);
  const double sn = std::sin(h);
  const double res = g.resolution_m();
  const double inv = 1.0 / s.resolution_m;
  const auto n = static_cast<std::int64_t>(s.nx) * s.ny;
  const bool spans_ok =
      s.resolution_m > 0.0 && std::ssize(s.p_obstacle) >= n && std::ssize(s.cls) >= n;
  for (std::int32_t j = 0; j < g.ny; ++j) {
    for (std::int32_t i = 0; i < g.nx; ++i) {
      const double u = (i + 0.5) * res;
      const double v = (j + 0.5) * res;
      const double x = p.origin_x_cm * 0.01 + c * u - sn * v;
      const double y = p.origin_y_cm * 0.01 + sn * u + c * v;
      std::uint8_t code = kCodeUnknown;
      const std::int64_t at =
          spans_ok ? snapshot_index(s, static_cast<std::int64_t>(std::floor(x * inv)),
                                    static_cast<std::int64_t>(std::floor(y * inv)))
                   : -1;
      if (at >= 0) {
        bool bad = false;
        code = quantise(s.cls[static_cast<std::size_t>(at)],
                        s.p_obstacle[static_cast<std::size_t>(at)], scale, bad);
        refused += bad ? 1U : 0U;
      }
      codes[static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx) +
            static_cast<std::size_t>(i)] = code;
    }
  }
  return refused;
}

}  // namespace terrastat::cancost
