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
  const bool supported =
      model == Model::kVlp16 || model == Model::kVlp16HiRes || model == Model::kHdl32e;
  if (!supported || calibration.num_lasers != model_info(model).num_lasers ||
      (mode != ReturnMode::kStrongest && mode != ReturnMode::kLast) || !(spin_hz > 0.0) ||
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
  // The packet period is 12 block periods: the first block time of the next packet.
  const double block_ns = model == Model::kHdl32e ? 46080.0 : 110592.0;
  period_ns_ = static_cast<TimeNs>(std::lround(block_ns * 12.0));
  return true;
}

double PacketEncoder::azimuth_units_at(TimeNs t) const noexcept {
  const double u = start_units_ + units_per_ns_ * static_cast<double>(t - start_ns_);
  return std::fmod(std::fmod(u, 36000.0) + 36000.0, 36000.0);
}

void PacketEncoder::write_header(DataPacket& p, TimeNs t) const noexcept {
  store_le32(p.data() + kStampOffset, toh_us_of(t));
  p[kReturnModeOffset] = static_cast<std::uint8_t>(mode_);
  p[kProductIdOffset] = model_info(model_).product_id;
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
