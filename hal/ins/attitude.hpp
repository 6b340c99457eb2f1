#pragma once
// Attitude conventions (docs/frames.md). terrastat: vehicle frame x forward, y left, z up;
// R_map_vehicle = Rz(yaw) Ry(pitch) Rx(roll), yaw counter-clockwise from east.
// NovAtel SPAN: vehicle frame x right, y forward, z up; roll right-handed about y (forward),
// pitch right-handed about x (right), azimuth left-handed about z, clockwise from north,
// applied azimuth, then pitch, then roll: R_enu_span = Rz(-azimuth) Rx(pitch) Ry(roll).
// Since v_span = Rz(+90 deg) v_terrastat, R_enu_vehicle = Rz(90 - azimuth) Ry(-pitch) Rx(roll).
namespace terrastat::hal::ins {

struct Attitude {
  double roll = 0.0;  // radians, terrastat convention
  double pitch = 0.0;
  double yaw = 0.0;  // (-pi, pi]
};

struct Quaternion {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

Attitude attitude_from_novatel(double roll_deg, double pitch_deg, double azimuth_deg) noexcept;

Quaternion quaternion_from_rpy(double roll, double pitch, double yaw) noexcept;
Attitude rpy_from_quaternion(const Quaternion& q) noexcept;
// Shortest-arc spherical interpolation, u in [0, 1].
Quaternion slerp(const Quaternion& a, const Quaternion& b, double u) noexcept;

// Rotation matrix R (row-major) of a terrastat attitude: columns are the vehicle axes in
// the map frame.
void rotation_matrix(const Attitude& a, double (&r)[3][3]) noexcept;

double wrap_pi(double angle) noexcept;

}  // namespace terrastat::hal::ins
