#pragma once
// One INS solution as any transport delivers it (NovAtel binary/ASCII, NovAtel CAN, NMEA
// 2000), still in the INS's units and conventions; ins_gate.hpp validates and converts it.
#include <array>
#include <cstdint>

#include "core/common/time.hpp"
#include "hal/ins/novatel_messages.hpp"

namespace terrastat::hal::ins {

struct InsSample {
  TimeNs t_gps_ns = 0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_ellipsoid_m = 0.0;
  double north_mps = 0.0;
  double east_mps = 0.0;
  double up_mps = 0.0;
  double roll_deg = 0.0;  // NovAtel convention (attitude.hpp)
  double pitch_deg = 0.0;
  double azimuth_deg = 0.0;
  std::uint32_t ins_status = 0;
  bool has_sigma = false;
  // lat, lon, hgt (m), vN, vE, vU (m/s), roll, pitch, azimuth (deg), as INSSTDEV orders them.
  std::array<float, 9> sigma{};
};

// INSPVA, INSPVAS or INSPVAX to a sample; false if the time fields are unusable.
bool sample_from_pva(const novatel::InsPva& pva, InsSample& out) noexcept;

}  // namespace terrastat::hal::ins
