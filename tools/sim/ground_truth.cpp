#include "tools/sim/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace terrastat::sim {

TruthCell truth_cell(const World& world, double x0, double y0, double size, const TruthParams& p) {
  TruthCell out;
  const int n = std::max(1, static_cast<int>(std::lround(size / p.sample_m)));
  const double step = size / n;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  double dev = 0.0;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const double x = x0 + (i + 0.5) * step;
      const double y = y0 + (j + 0.5) * step;
      const double t = world.top(x, y, p.clearance_m);
      dev = std::max(dev, std::fabs(t - world.natural_ground(x, y)));
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
  }
  out.relief_m = std::max(dev, hi - lo);
  out.obstacle = out.relief_m >= p.dz_max_m;
  const double cx = x0 + 0.5 * size;
  const double cy = y0 + 0.5 * size;
  const double e = 0.5 * size;
  const double gx = (world.natural_ground(cx + e, cy) - world.natural_ground(cx - e, cy)) / size;
  const double gy = (world.natural_ground(cx, cy + e) - world.natural_ground(cx, cy - e)) / size;
  out.slope_rad = std::atan(std::sqrt(gx * gx + gy * gy));
  return out;
}

double true_roll(const World& world, const PathPose& pose, const VehicleFootprint& v) {
  // Normal equations of z = a·u + b·w + c over the samples (u forward, w left).
  double s[3][3] = {};
  double r[3] = {};
  const double c = std::cos(pose.yaw);
  const double sn = std::sin(pose.yaw);
  const double hx = 0.5 * v.wheelbase_m;
  const double hy = 0.5 * v.track_width_m;
  const double corners[4][2] = {{hx, hy}, {hx, -hy}, {-hx, hy}, {-hx, -hy}};
  constexpr double kStep = 0.05;
  for (const auto& k : corners) {
    for (double du = -0.5 * v.patch_length_m; du <= 0.5 * v.patch_length_m; du += kStep) {
      for (double dw = -0.5 * v.patch_width_m; dw <= 0.5 * v.patch_width_m; dw += kStep) {
        const double u = k[0] + du;
        const double w = k[1] + dw;
        const double x = pose.x + c * u - sn * w;
        const double y = pose.y + sn * u + c * w;
        const double z = world.top(x, y, 2.5);
        const double row[3] = {u, w, 1.0};
        for (int a = 0; a < 3; ++a) {
          for (int b = 0; b < 3; ++b) {
            s[a][b] += row[a] * row[b];
          }
          r[a] += row[a] * z;
        }
      }
    }
  }
  // Cramer's rule for b (the 3 × 3 system is well conditioned: four separated patches).
  auto det3 = [](const double m[3][3]) {
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
           m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  double mb[3][3];
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      mb[a][b] = b == 1 ? r[a] : s[a][b];
    }
  }
  return std::atan(det3(mb) / det3(s));
}

}  // namespace terrastat::sim
