#include "hal/velodyne/position_packet.hpp"

#include <charconv>

#include "core/common/civil_date.hpp"
#include "hal/velodyne/packet_format.hpp"

namespace terrastat::hal::velodyne {
namespace {

constexpr std::uint32_t kHourUs = 3'600'000'000U;

int hex_digit(char c) {
  if (c >= '0' && c <= '9') {
    return c - '0';
  }
  if (c >= 'A' && c <= 'F') {
    return c - 'A' + 10;
  }
  if (c >= 'a' && c <= 'f') {
    return c - 'a' + 10;
  }
  return -1;
}

bool checksum_ok(std::string_view s, std::string_view& body) {
  const std::size_t star = s.find('*');
  body = s.substr(1, star == std::string_view::npos ? std::string_view::npos : star - 1);
  if (star == std::string_view::npos) {
    return true;
  }
  if (star + 3 > s.size()) {
    return false;
  }
  const int hi = hex_digit(s[star + 1]);
  const int lo = hex_digit(s[star + 2]);
  unsigned sum = 0;
  for (char c : body) {
    sum ^= static_cast<unsigned char>(c);
  }
  return hi >= 0 && lo >= 0 && sum == static_cast<unsigned>(hi * 16 + lo);
}

// The n-th comma-separated field (0 = talker/sentence id).
std::string_view field(std::string_view body, int n) {
  for (int i = 0; i < n; ++i) {
    const std::size_t c = body.find(',');
    if (c == std::string_view::npos) {
      return {};
    }
    body.remove_prefix(c + 1);
  }
  return body.substr(0, body.find(','));
}

bool to_double(std::string_view s, double& v) {
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc{} && p == s.data() + s.size();
}

bool two_digits(std::string_view s, std::size_t at, unsigned& v) {
  if (at + 2 > s.size() || s[at] < '0' || s[at] > '9' || s[at + 1] < '0' || s[at + 1] > '9') {
    return false;
  }
  v = static_cast<unsigned>((s[at] - '0') * 10 + (s[at + 1] - '0'));
  return true;
}

// ddmm.mmmm / dddmm.mmmm with hemisphere letter.
bool angle(std::string_view value, std::string_view hemi, int deg_digits, double& out) {
  double raw = 0.0;
  if (value.size() < static_cast<std::size_t>(deg_digits) + 2 || !to_double(value, raw)) {
    return false;
  }
  // dddmm.mmmm is at most 18000: anything else (huge, negative, NaN) is refused before the
  // integer cast, which would be undefined beyond int (found by velodyne_fuzz).
  if (!(raw >= 0.0 && raw < 18100.0)) {
    return false;
  }
  const double deg = static_cast<double>(static_cast<int>(raw / 100.0));
  out = deg + (raw - deg * 100.0) / 60.0;
  if (hemi == "S" || hemi == "W") {
    out = -out;
  }
  return (hemi == "N" || hemi == "S" || hemi == "E" || hemi == "W") && out >= -180.0 &&
         out <= 180.0;
}

bool utc_time(std::string_view hms, std::string_view dmy, TimeNs& out) {
  unsigned hh = 0, mm = 0, ss = 0, dd = 0, mo = 0, yy = 0;
  if (!two_digits(hms, 0, hh) || !two_digits(hms, 2, mm) || !two_digits(hms, 4, ss) ||
      !two_digits(dmy, 0, dd) || !two_digits(dmy, 2, mo) || !two_digits(dmy, 4, yy) || hh > 23 ||
      mm > 59 || ss > 60 || dd < 1 || dd > 31 || mo < 1 || mo > 12) {
    return false;
  }
  double frac = 0.0;
  if (hms.size() > 6 && (hms[6] != '.' || !to_double(hms.substr(6), frac))) {
    return false;
  }
  // Two-digit years: 1980-2079 (GPS era).
  const std::int64_t year = yy < 80 ? 2000 + yy : 1900 + yy;
  const std::int64_t days = days_from_civil(year, mo, dd);
  const std::int64_t seconds = (days * 24 + hh) * 3600 + std::int64_t{mm} * 60 + ss;
  out = seconds * kNsPerS + static_cast<TimeNs>(frac * 1e9);
  return true;
}

}  // namespace

std::optional<PositionPacket> parse_position_packet(std::span<const std::uint8_t> packet,
                                                    PositionError* error) noexcept {
  *error = PositionError::kNone;
  if (packet.size() != kPositionPacketSize) {
    *error = PositionError::kWrongSize;
    return std::nullopt;
  }
  PositionPacket p;
  p.toh_us = load_le32(packet.data() + kPosStampOffset);
  if (p.toh_us >= kHourUs) {
    *error = PositionError::kStampOutOfRange;
    return std::nullopt;
  }
  const std::uint8_t pps = packet[kPosPpsOffset];
  if (pps > 3) {
    *error = PositionError::kBadPps;
    return std::nullopt;
  }
  p.pps = static_cast<PpsStatus>(pps);
  std::size_t n = 0;
  while (n < kPosNmeaMax && packet[kPosNmeaOffset + n] >= 0x20 &&
         packet[kPosNmeaOffset + n] < 0x7F) {
    p.nmea[n] = static_cast<char>(packet[kPosNmeaOffset + n]);
    ++n;
  }
  p.nmea_length = static_cast<std::uint8_t>(n);
  return p;
}

std::optional<Gprmc> parse_gprmc(std::string_view s, NmeaError* error) noexcept {
  *error = NmeaError::kNone;
  if (s.size() < 7 || s[0] != '$' || s.substr(3, 3) != "RMC") {
    *error = NmeaError::kNotRmc;
    return std::nullopt;
  }
  std::string_view body;
  if (!checksum_ok(s, body)) {
    *error = NmeaError::kBadChecksum;
    return std::nullopt;
  }
  Gprmc r;
  r.valid = field(body, 2) == "A";
  const bool ok = utc_time(field(body, 1), field(body, 9), r.utc_ns) &&
                  (!r.valid || (angle(field(body, 3), field(body, 4), 2, r.latitude_deg) &&
                                angle(field(body, 5), field(body, 6), 3, r.longitude_deg)));
  if (!ok) {
    *error = NmeaError::kMalformed;
    return std::nullopt;
  }
  double knots = 0.0;
  if (to_double(field(body, 7), knots)) {
    r.speed_mps = knots * 1852.0 / 3600.0;
  }
  (void)to_double(field(body, 8), r.course_deg);
  return r;
}

}  // namespace terrastat::hal::velodyne
