#pragma once
// A spinning multi-beam lidar cast against a Scene: per beam and azimuth step, the ray is
// marched until it passes below the surface, then bisected to the crossing. Returns are in
// the sensor frame with their own time and a range noise.
#include <cstdint>
#include <random>
#include <vector>

#include "core/common/point.hpp"
#include "core/common/pose.hpp"
#include "tools/sim/scene.hpp"

namespace terrastat::sim {

struct LidarModel {
  std::vector<double> elevations_rad;  // one per beam
  double azimuth_step_rad = 0.8 * 3.14159265358979323846 / 180.0;
  double max_range_m = 40.0;
  double range_sigma_m = 0.01;
  double march_step_m = 0.1;
  static LidarModel vlp16();
};

// Distance along a unit ray (map frame) from `origin` to the scene's surface, or a negative
// number when nothing is hit within min(max_m, model.max_range_m) (the wire writer's
// per-firing cast, which bounds rays that rise above everything in the scene).
double ray_distance(const Scene& scene, const LidarModel& model, const double (&origin)[3],
                    const double (&direction)[3], double max_m);

// Casts the rays of azimuths [az0, az1) from the true lidar pose (map <- lidar), appending
// sensor-frame returns stamped t_ns.
void cast_sector(const Scene& scene, const LidarModel& model, const Pose& vehicle_truth,
                 const Extrinsic& mount, double az0, double az1, TimeNs t_ns, std::mt19937_64& rng,
                 std::vector<LidarPoint>& out);

}  // namespace terrastat::sim
