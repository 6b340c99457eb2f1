#pragma once
// A simulated drive: the vehicle follows a path over a Scene at constant speed while the
// lidar spins; each batch is one azimuth sector with the vehicle's true pose at the sector's
// time and the pose an INS with attitude noise would report.
#include <cstdint>

#include "tools/sim/lidar_sim.hpp"
#include "tools/sim/scene.hpp"
#include "tools/sim/sequence_file.hpp"

namespace terrastat::sim {

struct DriveConfig {
  double length_m = 40.0;
  double speed_mps = 2.0;
  double spin_hz = 5.0;
  int sectors_per_revolution = 10;
  double ins_attitude_sigma_rad = 0.5 * 3.14159265358979323846 / 180.0;  // roll and pitch
  double ins_position_sigma_m = 0.02;
  double lidar_height_m = 1.8;
  std::uint64_t seed = 2013;
};

// True vehicle pose at distance s along the drive's path (east along y = 0, level with the
// ground's slope, wheels on the ground), stamped t_ns.
Pose truth_at(const Scene& scene, double s, TimeNs t_ns);

Sequence simulate_drive(const Scene& scene, const LidarModel& lidar, const DriveConfig& cfg);

}  // namespace terrastat::sim
