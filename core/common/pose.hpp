#pragma once
// Vehicle pose in the local map frame with the uncertainties the INS reports.
//
// Frames (docs/frames.md): map frame is ENU (x east, y north, z up), origin fixed at
// start-up. Vehicle frame is x forward, y left, z up. Attitude is the intrinsic Z-Y-X
// sequence: R_map_vehicle = Rz(yaw) * Ry(pitch) * Rx(roll); yaw is measured from east,
// counter-clockwise (NovAtel azimuth a, clockwise from north, gives yaw = pi/2 - a).
#include <type_traits>

#include "core/common/time.hpp"

namespace terrastat {

struct PoseSigma {
  double east = 0.0;  // metres (1 sigma)
  double north = 0.0;
  double up = 0.0;
  double roll = 0.0;  // radians (1 sigma)
  double pitch = 0.0;
  double yaw = 0.0;
};

struct Pose {
  TimeNs t_ns = 0;    // GPS-referenced nanoseconds
  double x = 0.0;     // metres, map frame (east)
  double y = 0.0;     // north
  double z = 0.0;     // up
  double roll = 0.0;  // radians
  double pitch = 0.0;
  double yaw = 0.0;
  PoseSigma sigma;
};
static_assert(std::is_trivially_copyable_v<Pose>);

// Rigid transform from the lidar frame to the vehicle frame (mount calibration).
struct Extrinsic {
  double x = 0.0;  // metres
  double y = 0.0;
  double z = 0.0;
  double roll = 0.0;  // radians, same Z-Y-X convention as Pose
  double pitch = 0.0;
  double yaw = 0.0;
};

}  // namespace terrastat
