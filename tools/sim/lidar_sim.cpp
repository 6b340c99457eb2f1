#include "tools/sim/lidar_sim.hpp"

#include <algorithm>
#include <cmath>

#include "core/terrain/rotation.hpp"

namespace terrastat::sim {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Ray {
  double o[3];
  double d[3];
};

// Distance along the ray to the surface within max_m, or a negative number for no hit.
double hit_distance(const Scene& s, const Ray& r, double step_m, double max_m) {
  double prev = 0.0;
  for (double t = step_m; t <= max_m; t += step_m) {
    const double x = r.o[0] + t * r.d[0], y = r.o[1] + t * r.d[1], z = r.o[2] + t * r.d[2];
    if (z <= s.height(x, y)) {
      double lo = prev, hi = t;
      for (int i = 0; i < 20; ++i) {
        const double mid = 0.5 * (lo + hi);
        const bool below =
            r.o[2] + mid * r.d[2] <= s.height(r.o[0] + mid * r.d[0], r.o[1] + mid * r.d[1]);
        (below ? hi : lo) = mid;
      }
      return hi;
    }
    prev = t;
  }
  return -1.0;
}

// Rank of a beam's elevation among all beams (0 = lowest), the driver convention for "ring".
std::uint8_t ring_of(const LidarModel& m, std::size_t beam) {
  std::uint8_t rank = 0;
  for (const double e : m.elevations_rad) {
    rank = static_cast<std::uint8_t>(rank + (e < m.elevations_rad[beam] ? 1 : 0));
  }
  return rank;
}

}  // namespace

double ray_distance(const Scene& scene, const LidarModel& model, const double (&origin)[3],
                    const double (&direction)[3], double max_m) {
  const Ray r{{origin[0], origin[1], origin[2]}, {direction[0], direction[1], direction[2]}};
  return hit_distance(scene, r, model.march_step_m, std::min(max_m, model.max_range_m));
}

LidarModel LidarModel::vlp16() {
  LidarModel m;
  for (const double e : {-15, 1, -13, 3, -11, 5, -9, 7, -7, 9, -5, 11, -3, 13, -1, 15}) {
    m.elevations_rad.push_back(e * kDeg);
  }
  return m;
}

void cast_sector(const Scene& scene, const LidarModel& model, const Pose& vehicle,
                 const Extrinsic& mount, double az0, double az1, TimeNs t_ns, std::mt19937_64& rng,
                 std::vector<LidarPoint>& out) {
  const Mat3 rv = rotation_zyx(vehicle.roll, vehicle.pitch, vehicle.yaw);
  const Mat3 rl = rotation_zyx(mount.roll, mount.pitch, mount.yaw);
  const Mat3 r = mat_mul(rv, rl);
  const double mt[3] = {mount.x, mount.y, mount.z};
  Ray ray{};
  for (std::size_t i = 0; i < 3; ++i) {
    ray.o[i] = rv[3 * i] * mt[0] + rv[3 * i + 1] * mt[1] + rv[3 * i + 2] * mt[2];
  }
  ray.o[0] += vehicle.x;
  ray.o[1] += vehicle.y;
  ray.o[2] += vehicle.z;
  std::normal_distribution<double> noise(0.0, model.range_sigma_m);
  for (double az = az0; az < az1; az += model.azimuth_step_rad) {
    for (std::size_t b = 0; b < model.elevations_rad.size(); ++b) {
      const double el = model.elevations_rad[b];
      const double s[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      for (std::size_t i = 0; i < 3; ++i) {
        ray.d[i] = r[3 * i] * s[0] + r[3 * i + 1] * s[1] + r[3 * i + 2] * s[2];
      }
      const double dist = hit_distance(scene, ray, model.march_step_m, model.max_range_m);
      if (dist <= 0.0) {
        continue;
      }
      const double measured = dist + noise(rng);
      LidarPoint p;
      p.x = static_cast<float>(measured * s[0]);
      p.y = static_cast<float>(measured * s[1]);
      p.z = static_cast<float>(measured * s[2]);
      p.intensity = 100.0F;
      p.t_ns = t_ns;
      p.laser = static_cast<std::uint8_t>(b);
      p.ring = ring_of(model, b);
      p.azimuth_rad = static_cast<float>(az);
      out.push_back(p);
    }
  }
}

}  // namespace terrastat::sim
