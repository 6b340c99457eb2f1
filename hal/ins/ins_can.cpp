#include "hal/ins/ins_can.hpp"

#include <cmath>
#include <numbers>

#include "hal/ins/time_base.hpp"

namespace terrastat::hal::ins {
namespace {

using Bytes = std::span<const std::uint8_t>;

std::uint64_t le(Bytes p, std::size_t o, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v |= static_cast<std::uint64_t>(p[o + i]) << (8U * i);
  }
  return v;
}

// Two's-complement field of n bytes.
std::int64_t sle(Bytes p, std::size_t o, std::size_t n) {
  const std::uint64_t v = le(p, o, n);
  const std::uint64_t sign = 1ULL << (8U * n - 1U);
  return n == 8 ? static_cast<std::int64_t>(v)
                : static_cast<std::int64_t>(v ^ sign) - static_cast<std::int64_t>(sign);
}

double i16(Bytes p, std::size_t o, double scale) {
  return static_cast<double>(sle(p, o, 2)) * scale;
}
float u16f(Bytes p, std::size_t o, float scale) { return static_cast<float>(le(p, o, 2)) * scale; }

constexpr double kLatLonScale = 180.0 / 549755813888.0;  // 180 / 2^39

}  // namespace

std::optional<InsPvaCmp> decode_inspvacmp(Bytes p) noexcept {
  if (p.size() < kInsPvaCmpBytes) {
    return std::nullopt;
  }
  InsPvaCmp c;
  c.seconds = static_cast<double>(le(p, 0, 4)) * 1e-3;
  c.ins_status = p[4];
  c.position_type = p[5];
  c.latitude_deg = static_cast<double>(sle(p, 6, 5)) * kLatLonScale;
  c.longitude_deg = static_cast<double>(sle(p, 11, 5)) * kLatLonScale;
  c.height_m = static_cast<double>(sle(p, 16, 4)) * 1e-4;
  c.north_mps = i16(p, 20, 0.002);
  c.east_mps = i16(p, 22, 0.002);
  c.up_mps = i16(p, 24, 0.002);
  c.roll_deg = i16(p, 26, 0.01);
  c.pitch_deg = i16(p, 28, 0.01);
  c.azimuth_deg = static_cast<double>(le(p, 30, 2)) * 0.01;
  c.azimuth_rate_dps = i16(p, 32, 0.01);
  return c;
}

std::optional<InsPvaSdCmp> decode_inspvasdcmp(Bytes p) noexcept {
  if (p.size() < kInsPvaSdCmpBytes) {
    return std::nullopt;
  }
  InsPvaSdCmp s;
  s.week = static_cast<std::uint16_t>(le(p, 0, 2));
  s.seconds = static_cast<double>(le(p, 2, 4)) * 1e-3;
  for (std::size_t i = 0; i < 6; ++i) {
    s.sigma[i] = u16f(p, 6 + 2 * i, 0.001F);
  }
  for (std::size_t i = 6; i < 9; ++i) {
    s.sigma[i] = u16f(p, 6 + 2 * i, 0.01F);
  }
  s.time_since_update_s = p[24];
  s.position_type = p[25];
  s.extended_status = static_cast<std::uint32_t>(le(p, 26, 4));
  return s;
}

std::optional<N2kAttitude> decode_127257(Bytes p) noexcept {
  // 0x7FFF marks "not available" in NMEA 2000 signed fields.
  if (p.size() < 7 || le(p, 1, 2) == 0x7FFF || le(p, 3, 2) == 0x7FFF || le(p, 5, 2) == 0x7FFF) {
    return std::nullopt;
  }
  return N2kAttitude{i16(p, 1, 1e-4), i16(p, 3, 1e-4), i16(p, 5, 1e-4)};
}

std::optional<N2kPosition> decode_129025(Bytes p) noexcept {
  if (p.size() < 8 || le(p, 0, 4) == 0x7FFFFFFF || le(p, 4, 4) == 0x7FFFFFFF) {
    return std::nullopt;
  }
  N2kPosition pos;
  pos.latitude_deg = static_cast<double>(sle(p, 0, 4)) * 1e-7;
  pos.longitude_deg = static_cast<double>(sle(p, 4, 4)) * 1e-7;
  pos.method = 1;
  return pos;
}

std::optional<N2kPosition> decode_129029(Bytes p) noexcept {
  if (p.size() < 43 || le(p, 7, 8) == 0x7FFFFFFFFFFFFFFFULL) {
    return std::nullopt;
  }
  N2kPosition pos;
  pos.latitude_deg = static_cast<double>(sle(p, 7, 8)) * 1e-16;
  pos.longitude_deg = static_cast<double>(sle(p, 15, 8)) * 1e-16;
  pos.has_altitude = le(p, 23, 8) != 0x7FFFFFFFFFFFFFFFULL;
  pos.altitude_m = static_cast<double>(sle(p, 23, 8)) * 1e-6;
  pos.method = static_cast<std::uint8_t>(p[31] >> 4U);
  return pos;
}

bool InsCanDecoder::is_fast_packet(std::uint32_t pgn) const noexcept {
  return pgn == config_.inspvacmp_pgn || pgn == config_.inspvasdcmp_pgn || pgn == 129029U;
}

bool InsCanDecoder::push(const CanFrame& frame, TimeNs t_gps_ns, InsSample& out) noexcept {
  if (!frame.extended) {
    ++stats_.ignored_pgn;
    return false;
  }
  const auto id = n2k::parse_j1939_id(frame.id);
  if (!is_fast_packet(id.pgn)) {
    return on_payload(id.pgn, std::span(frame.data.data(), std::min<std::size_t>(frame.len, 8)),
                      t_gps_ns, out);
  }
  n2k::FastPacketMessage m;
  if (!assembler_.push(frame, t_gps_ns, m)) {
    return false;
  }
  return on_payload(m.pgn, m.payload, t_gps_ns, out);
}

bool InsCanDecoder::on_payload(std::uint32_t pgn, Bytes p, TimeNs t_gps_ns,
                               InsSample& out) noexcept {
  ++stats_.messages;
  if (pgn == config_.inspvacmp_pgn) {
    return on_inspvacmp(p, out);
  }
  if (pgn == config_.inspvasdcmp_pgn) {
    sigma_ = decode_inspvasdcmp(p);
    stats_.bad_payload += sigma_ ? 0U : 1U;
    return false;
  }
  if (pgn == 129025U || pgn == 129029U) {
    auto pos = pgn == 129025U ? decode_129025(p) : decode_129029(p);
    if (!pos) {
      ++stats_.bad_payload;
      return false;
    }
    if (!pos->has_altitude && position_ && position_->has_altitude) {
      pos->has_altitude = true;  // the rapid update keeps the last full fix's altitude
      pos->altitude_m = position_->altitude_m;
    }
    position_ = pos;
    position_t_ns_ = t_gps_ns;
    return false;
  }
  if (pgn == 127257U) {
    return on_attitude(p, t_gps_ns, out);
  }
  --stats_.messages;
  ++stats_.ignored_pgn;
  return false;
}

bool InsCanDecoder::on_inspvacmp(Bytes p, InsSample& out) noexcept {
  const auto c = decode_inspvacmp(p);
  if (!c) {
    ++stats_.bad_payload;
    return false;
  }
  if (!sigma_) {
    ++stats_.waiting_for_week;
    return false;
  }
  const auto t = gps_time_ns(sigma_->week, c->seconds);
  const auto t_sigma = gps_time_ns(sigma_->week, sigma_->seconds);
  if (!t || !t_sigma) {
    ++stats_.bad_payload;
    return false;
  }
  out = {};
  // Week rollover between the two logs: the CMP log is then just after the week start.
  out.t_gps_ns = *t < *t_sigma - kNsPerWeek / 2 ? *t + kNsPerWeek : *t;
  out.latitude_deg = c->latitude_deg;
  out.longitude_deg = c->longitude_deg;
  out.height_ellipsoid_m = c->height_m;
  out.north_mps = c->north_mps;
  out.east_mps = c->east_mps;
  out.up_mps = c->up_mps;
  out.roll_deg = c->roll_deg;
  out.pitch_deg = c->pitch_deg;
  out.azimuth_deg = c->azimuth_deg;
  out.ins_status = c->ins_status;
  out.has_sigma = std::abs(out.t_gps_ns - *t_sigma) <= config_.max_sigma_age_ns;
  out.sigma = sigma_->sigma;
  ++stats_.samples;
  return true;
}

bool InsCanDecoder::on_attitude(Bytes p, TimeNs t_gps_ns, InsSample& out) noexcept {
  const auto att = decode_127257(p);
  if (!att) {
    ++stats_.bad_payload;
    return false;
  }
  if (!position_ || !position_->has_altitude ||
      std::abs(t_gps_ns - position_t_ns_) > config_.max_pairing_gap_ns) {
    ++stats_.unpaired;
    return false;
  }
  constexpr double kToDeg = 180.0 / std::numbers::pi;
  out = {};
  out.t_gps_ns = t_gps_ns;
  out.latitude_deg = position_->latitude_deg;
  out.longitude_deg = position_->longitude_deg;
  out.height_ellipsoid_m = position_->altitude_m;
  // NMEA 2000 attitude: yaw is the heading clockwise from north, pitch bow-up and roll
  // starboard-down positive, i.e. NovAtel's azimuth, pitch and roll.
  out.azimuth_deg = std::fmod(att->yaw_rad * kToDeg + 360.0, 360.0);
  out.pitch_deg = att->pitch_rad * kToDeg;
  out.roll_deg = att->roll_rad * kToDeg;
  // No INS status on NMEA 2000: a GNSS fix method other than none/dead-reckoning counts
  // as a good solution, dead reckoning as a free-running one.
  out.ins_status = position_->method == 0 ? 0U : (position_->method == 6 ? 6U : 3U);
  out.has_sigma = true;
  out.sigma = config_.n2k_sigma;
  ++stats_.samples;
  return true;
}

}  // namespace terrastat::hal::ins
