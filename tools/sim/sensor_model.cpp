#include "tools/sim/sensor_model.hpp"

#include <cmath>

namespace terrastat::sim {
namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;
}  // namespace

SensorModel SensorModel::vlp16() {
  SensorModel m;
  m.name = "VLP-16";
  for (int k = 0; k < 16; ++k) {
    m.elevations_rad.push_back((-15.0 + 2.0 * k) * kDeg);
  }
  m.azimuth_step_rad = 0.2 * kDeg;
  m.range_sigma_m = 0.03;
  m.dropout = 0.02;
  m.mount_height_m = 1.8;
  return m;
}

SensorModel SensorModel::hdl32e() {
  SensorModel m;
  m.name = "HDL-32E";
  for (int k = 0; k < 32; ++k) {
    m.elevations_rad.push_back((-30.67 + 1.33 * k) * kDeg);
  }
  m.azimuth_step_rad = 0.16 * kDeg;
  m.range_sigma_m = 0.02;
  m.dropout = 0.02;
  m.mount_height_m = 1.8;
  return m;
}

SensorModel SensorModel::hdl64e() {
  SensorModel m;
  m.name = "HDL-64E";
  for (int k = 0; k < 32; ++k) {
    m.elevations_rad.push_back((2.0 - k / 3.0) * kDeg);
  }
  for (int k = 0; k < 32; ++k) {
    m.elevations_rad.push_back((-8.83 - 0.5 * k) * kDeg);
  }
  m.azimuth_step_rad = 0.17 * kDeg;
  m.range_sigma_m = 0.02;
  m.dropout = 0.03;
  m.mount_height_m = 1.73;
  return m;
}

SensorModel SensorModel::sick_pair(double pitch_a_deg, double pitch_b_deg) {
  SensorModel m;
  m.name = "SICK " + std::to_string(pitch_a_deg).substr(0, 4) + "°/" +
           std::to_string(pitch_b_deg).substr(0, 4) + "°";
  m.kind = Kind::kLine;
  m.elevations_rad = {-pitch_a_deg * kDeg, -pitch_b_deg * kDeg};
  m.azimuth_step_rad = 0.5 * kDeg;
  m.fan_rad = 180.0 * kDeg;
  m.rate_hz = 75.0;
  m.range_sigma_m = 0.01;
  m.mount_height_m = 1.7;
  return m;
}

bool SensorModel::by_name(const std::string& name, SensorModel& out) {
  if (name == "vlp16") {
    out = vlp16();
  } else if (name == "hdl32e") {
    out = hdl32e();
  } else if (name == "hdl64e") {
    out = hdl64e();
  } else if (name == "sick_12_20") {
    out = sick_pair(12.0, 20.0);
  } else if (name == "sick_3.8_20") {
    out = sick_pair(3.8, 20.0);
  } else {
    return false;
  }
  return true;
}

double InsErrorModel::true_sigma_rad() const noexcept {
  switch (kind) {
    case Kind::kUniform:
      return a_rad / std::sqrt(12.0);
    case Kind::kNormal:
      return a_rad;
    case Kind::kNone:
      break;
  }
  return 0.01 * kDeg;
}

}  // namespace terrastat::sim
