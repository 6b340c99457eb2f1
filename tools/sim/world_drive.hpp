#pragma once
// A drive over a World (world.hpp) with a SensorModel and an INS error model: the vehicle
// follows a straight line at constant speed with its wheels on the natural ground (true
// pitch and roll from the ground's slope along and across the heading); each batch is one
// sector of a spinning lidar or one scan of the line lasers, cast from the true pose at the
// batch's start, with every return stamped with its own firing time. The batch's reported
// pose carries the INS's attitude error and the σ it reports. A `length_m` of 0 is a vehicle
// standing still for `revolutions` revolutions (single-scan experiments).
#include <cstdint>

#include "tools/sim/sensor_model.hpp"
#include "tools/sim/sequence_file.hpp"
#include "tools/sim/world.hpp"

namespace terrastat::sim {

struct DrivePlan {
  double x0 = 0.0;  // start, m
  double y0 = 0.0;
  double heading_rad = 0.0;  // yaw, from east counter-clockwise
  double length_m = 20.0;
  double speed_mps = 2.0;
  double revolutions = 1.0;  // when length_m == 0
  std::uint64_t seed = 2013;
};

// The true vehicle pose (wheels on the natural ground) at a point and heading.
Pose ground_pose(const World& world, double x, double y, double heading_rad);

Sequence simulate_world_drive(const World& world, const SensorModel& sensor,
                              const InsErrorModel& ins, const DrivePlan& plan);

}  // namespace terrastat::sim
