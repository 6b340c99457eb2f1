#pragma once
// Decoded NovAtel logs, in the units the receiver sends (degrees, metres, m/s) so that the
// decoders stay checkable against NovAtel's documentation and other drivers' tests; the
// conversion to SI radians and the map frame happens once, in ins_solution.hpp.
#include <array>
#include <cstdint>
#include <variant>

#include "core/common/time.hpp"

namespace terrastat::hal::novatel {

struct Header {
  std::uint16_t message_id = 0;
  bool short_header = false;
  bool ascii = false;
  std::uint8_t time_status = 0;  // long headers only (0 when absent)
  std::uint16_t week = 0;
  std::uint32_t ms_of_week = 0;  // binary; ASCII headers carry seconds, stored here in ms
  std::uint32_t receiver_status = 0;
  std::uint16_t sequence = 0;
  std::uint8_t port = 0;
};

// Position, velocity and attitude from INSPVA, INSPVAS or INSPVAX.
struct InsPva {
  std::uint32_t week = 0;
  double seconds = 0.0;  // GPS seconds of week of the solution
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;      // INSPVA(S): ellipsoidal; INSPVAX: above mean sea level
  float undulation_m = 0.0F;  // INSPVAX only: ellipsoidal height = height + undulation
  double north_mps = 0.0;
  double east_mps = 0.0;
  double up_mps = 0.0;
  double roll_deg = 0.0;
  double pitch_deg = 0.0;
  double azimuth_deg = 0.0;
  std::uint32_t ins_status = 0;
  std::uint32_t position_type = 0;  // INSPVAX only
  bool has_sigma = false;           // INSPVAX only
  // Standard deviations, INSSTDEV order: lat, lon, hgt (m), vN, vE, vU (m/s), roll, pitch,
  // azimuth (deg).
  std::array<float, 9> sigma{};
  std::uint32_t extended_status = 0;
  std::uint16_t time_since_update_s = 0;
};

struct InsStdev {
  std::array<float, 9> sigma{};  // same order as InsPva::sigma
  std::uint32_t extended_status = 0;
  std::uint16_t time_since_update_s = 0;
};

struct InsCov {
  std::uint32_t week = 0;
  double seconds = 0.0;
  std::array<double, 9> position{};  // m^2, row-major 3x3 (x, y, z local level)
  std::array<double, 9> attitude{};  // deg^2
  std::array<double, 9> velocity{};  // (m/s)^2
};

// CORRIMUDATA / CORRIMUS: increments over the logging interval, in NovAtel's vehicle frame.
struct CorrImu {
  std::uint32_t week = 0;            // CORRIMUDATA only (CORRIMUS takes it from the header)
  std::uint32_t imu_data_count = 0;  // CORRIMUS only
  double seconds = 0.0;              // GPS seconds of week (CORRIMUS: from the header)
  double pitch_rate = 0.0;           // rad about x (right)
  double roll_rate = 0.0;            // rad about y (forward)
  double yaw_rate = 0.0;             // rad about z (up)
  double lateral_acc = 0.0;
  double longitudinal_acc = 0.0;
  double vertical_acc = 0.0;
};

struct BestPos {
  std::uint32_t solution_status = 0;
  std::uint32_t position_type = 0;
  double latitude_deg = 0.0;
  double longitude_deg = 0.0;
  double height_m = 0.0;  // above mean sea level
  float undulation_m = 0.0F;
  std::uint32_t datum = 0;
  std::array<float, 3> sigma{};  // lat, lon, hgt (m)
  float diff_age_s = 0.0F;
  float solution_age_s = 0.0F;
  std::uint8_t satellites_tracked = 0;
  std::uint8_t satellites_used = 0;
};

struct TimeLog {
  std::uint32_t clock_status = 0;
  double offset_s = 0.0;  // receiver clock offset
  double offset_std_s = 0.0;
  double utc_offset_s = 0.0;  // GPS time + utc_offset = UTC (negative: -18 s in 2017+)
  std::uint32_t utc_year = 0;
  std::uint8_t utc_month = 0;
  std::uint8_t utc_day = 0;
  std::uint8_t utc_hour = 0;
  std::uint8_t utc_minute = 0;
  std::uint32_t utc_ms = 0;
  std::uint32_t utc_status = 0;
};

using Body = std::variant<std::monostate, InsPva, InsStdev, InsCov, CorrImu, BestPos, TimeLog>;

struct Message {
  Header header;
  Body body;
};

}  // namespace terrastat::hal::novatel
