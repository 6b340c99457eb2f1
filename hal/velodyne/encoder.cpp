#include "hal/velodyne/encoder.hpp"

#include <cstdio>

#include "core/common/floor_div.hpp"

namespace terrastat::hal::velodyne {
namespace {

std::uint32_t toh_us_of(TimeNs t) {
  const TimeNs in_hour = floor_mod(t, kNsPerHour);
  return static_cast<std::uint32_t>(in_hour / kNsPerUs);
}

}  // namespace

bool PacketEncoder::init(Model model, const Calibration& calibration, ReturnMode mode,
                         double spin_hz, double start_azimuth_deg, TimeNs start_ns) noexcept {
  const bool hdl64 = model == Model::kHdl64e;
  const bool supported =
      model == Model::kVlp16 || model == Model::kVlp16HiRes || model == Model::kHdl32e || hdl64;
  const bool mode_ok = mode == ReturnMode::kStrongest || mode == ReturnMode::kLast ||
                       (hdl64 && mode == ReturnMode::kDual);
  bool two_point = false;
  for (std::size_t i = 0; i < calibration.num_lasers && i < kMaxLasers; ++i) {
    two_point = two_point || calibration.lasers[i].two_point;
  }
  if (!supported || !mode_ok || two_point ||
      calibration.num_lasers != model_info(model).num_lasers || !(spin_hz > 0.0) ||
      spin_hz > 20.0) {
    return false;
  }
  model_ = model;
  calibration_ = calibration;
  mode_ = mode;
  table_ = make_firing_table(model, mode);
  units_per_ns_ = static_cast<double>(kAzimuthUnits) * spin_hz / 1e9;
  start_units_ = start_azimuth_deg * 100.0;
  start_ns_ = start_ns;
  t_ns_ = start_ns;
  // The packet period: the first firing of the next packet follows the last of this one.
  // 16/32 lasers: 12 firing groups (VLP-16: a block, HDL-32E: 46.08 us); HDL-64E: its 6
  // columns of 48 us, or 3 of 57.6 us in dual return.
  double period_ns = (model == Model::kHdl32e ? 46080.0 : 110592.0) * 12.0;
  if (hdl64) {
    period_ns = mode == ReturnMode::kDual ? 3.0 * 57600.0 : 6.0 * 48000.0;
  }
  period_ns_ = static_cast<TimeNs>(std::lround(period_ns));
  column_ = {};
  return true;
}

double PacketEncoder::azimuth_units_at(TimeNs t) const noexcept {
  const double u = start_units_ + units_per_ns_ * static_cast<double>(t - start_ns_);
  return std::fmod(std::fmod(u, 36000.0) + 36000.0, 36000.0);
}

void PacketEncoder::write_header(DataPacket& p, TimeNs t) const noexcept {
  store_le32(p.data() + kStampOffset, toh_us_of(t));
  // HDL-64E: status type / value bytes (rolling status, not simulated): left 0.
  if (model_ != Model::kHdl64e) {
    p[kReturnModeOffset] = static_cast<std::uint8_t>(mode_);
    p[kProductIdOffset] = model_info(model_).product_id;
  }
}

Calibration simulated_hdl64e_calibration() noexcept {
  constexpr double kDeg = std::numbers::pi / 180.0;
  Calibration c;
  c.num_lasers = 64;
  c.distance_resolution_m = model_info(Model::kHdl64e).distance_resolution_m;
  for (std::size_t k = 0; k < 32; ++k) {
    c.lasers[k].vert_rad = (2.0 - static_cast<double>(k) / 3.0) * kDeg;
    c.lasers[32 + k].vert_rad = (-8.83 - 0.5 * static_cast<double>(k)) * kDeg;
  }
  c.compute_rings();
  return c;
}

PositionPacketBytes encode_position_packet(TimeNs t_utc_ns, PpsStatus pps,
                                           std::string_view nmea) noexcept {
  PositionPacketBytes p{};
  store_le32(p.data() + kPosStampOffset, toh_us_of(t_utc_ns));
  p[kPosPpsOffset] = static_cast<std::uint8_t>(pps);
  const std::size_t n = std::min(nmea.size(), kPosNmeaMax - 1);
  for (std::size_t i = 0; i < n; ++i) {
    p[kPosNmeaOffset + i] = static_cast<std::uint8_t>(nmea[i]);
  }
  return p;
}

std::string_view make_gprmc(TimeNs t, double lat, double lon, bool valid,
                            std::span<char> buf) noexcept {
  const TimeNs day_ns = 86400 * kNsPerS;
  const std::int64_t days = t / day_ns;
  const TimeNs in_day = t % day_ns;
  // civil_from_days (Howard Hinnant)
  const std::int64_t z = days + 719468;
  const std::int64_t era = z / 146097;
  const std::int64_t doe = z - era * 146097;
  const std::int64_t yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const std::int64_t doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const std::int64_t mp = (5 * doy + 2) / 153;
  const std::int64_t d = doy - (153 * mp + 2) / 5 + 1;
  const std::int64_t m = mp < 10 ? mp + 3 : mp - 9;
  const std::int64_t y = yoe + era * 400 + (m <= 2 ? 1 : 0);
  const double alat = std::abs(lat);
  const double alon = std::abs(lon);
  const double lat_nmea = std::floor(alat) * 100.0 + (alat - std::floor(alat)) * 60.0;
  const double lon_nmea = std::floor(alon) * 100.0 + (alon - std::floor(alon)) * 60.0;
  const std::int64_t s = in_day / kNsPerS;
  const std::int64_t cs = (in_day % kNsPerS) / (10 * kNsPerMs);
  int n = std::snprintf(buf.data(), buf.size(),
                        "$GPRMC,%02lld%02lld%02lld.%02lld,%c,%09.4f,%c,%010.4f,%c,000.0,000.0,"
                        "%02lld%02lld%02lld,,,A",
                        static_cast<long long>(s / 3600), static_cast<long long>((s / 60) % 60),
                        static_cast<long long>(s % 60), static_cast<long long>(cs),
                        valid ? 'A' : 'V', lat_nmea, lat < 0 ? 'S' : 'N', lon_nmea,
                        lon < 0 ? 'W' : 'E', static_cast<long long>(d), static_cast<long long>(m),
                        static_cast<long long>(y % 100));
  if (n < 0 || static_cast<std::size_t>(n) + 4 >= buf.size()) {
    return {};
  }
  unsigned sum = 0;
  for (int i = 1; i < n; ++i) {
    sum ^= static_cast<unsigned char>(buf[static_cast<std::size_t>(i)]);
  }
  n += std::snprintf(buf.data() + n, buf.size() - static_cast<std::size_t>(n), "*%02X", sum);
  return {buf.data(), static_cast<std::size_t>(n)};
}

}  // namespace terrastat::hal::velodyne
