// Binary log bodies (protocols.md section 3; offsets from the end of the header).
#include <span>

#include "core/common/le_bytes.hpp"
#include "hal/ins/novatel_decode.hpp"
#include "hal/ins/novatel_protocol.hpp"

namespace terrastat::hal::novatel {
namespace {

using Bytes = std::span<const std::byte>;
using le::f32;
using le::f64;
using le::u16;
using le::u32;
using le::u8;

Header decode_header(const Frame& f) {
  Header h;
  const Bytes s = f.header;
  h.message_id = f.message_id;
  h.ascii = false;
  if (f.format == FrameFormat::kBinaryShort) {
    h.short_header = true;
    h.week = u16(s, 6);
    h.ms_of_week = u32(s, 8);
    return h;
  }
  h.port = u8(s, 7);
  h.sequence = u16(s, 10);
  h.time_status = u8(s, 13);
  h.week = u16(s, 14);
  h.ms_of_week = u32(s, 16);
  h.receiver_status = u32(s, 20);
  return h;
}

void read_sigmas(Bytes b, std::size_t offset, InsPva& out) {
  for (std::size_t i = 0; i < out.sigma.size(); ++i) {
    out.sigma[i] = f32(b, offset + 4 * i);
  }
}

// INSPVA and INSPVAS share the 88-byte body.
InsPva decode_inspva(Bytes b) {
  InsPva p;
  p.week = u32(b, 0);
  p.seconds = f64(b, 4);
  p.latitude_deg = f64(b, 12);
  p.longitude_deg = f64(b, 20);
  p.height_m = f64(b, 28);
  p.north_mps = f64(b, 36);
  p.east_mps = f64(b, 44);
  p.up_mps = f64(b, 52);
  p.roll_deg = f64(b, 60);
  p.pitch_deg = f64(b, 68);
  p.azimuth_deg = f64(b, 76);
  p.ins_status = u32(b, 84);
  return p;
}

InsPva decode_inspvax(Bytes b, const Header& h) {
  InsPva p;
  p.week = h.week;
  p.seconds = static_cast<double>(h.ms_of_week) * 1e-3;
  p.ins_status = u32(b, 0);
  p.position_type = u32(b, 4);
  p.latitude_deg = f64(b, 8);
  p.longitude_deg = f64(b, 16);
  p.height_m = f64(b, 24);
  p.undulation_m = f32(b, 32);
  p.north_mps = f64(b, 36);
  p.east_mps = f64(b, 44);
  p.up_mps = f64(b, 52);
  p.roll_deg = f64(b, 60);
  p.pitch_deg = f64(b, 68);
  p.azimuth_deg = f64(b, 76);
  read_sigmas(b, 84, p);
  p.has_sigma = true;
  p.extended_status = u32(b, 120);
  p.time_since_update_s = u16(b, 124);
  return p;
}

InsStdev decode_insstdev(Bytes b) {
  InsStdev s;
  for (std::size_t i = 0; i < s.sigma.size(); ++i) {
    s.sigma[i] = f32(b, 4 * i);
  }
  s.extended_status = u32(b, 36);
  s.time_since_update_s = u16(b, 40);
  return s;
}

InsCov decode_inscov(Bytes b) {
  InsCov c;
  c.week = u32(b, 0);
  c.seconds = f64(b, 4);
  for (std::size_t i = 0; i < 9; ++i) {
    c.position[i] = f64(b, 12 + 8 * i);
    c.attitude[i] = f64(b, 84 + 8 * i);
    c.velocity[i] = f64(b, 156 + 8 * i);
  }
  return c;
}

// CORRIMUDATA (812): week u32, seconds f64, then the six f64 increments. CORRIMUS (2264,
// OEM7 layout): IMU data count u32, the six f64 increments, two reserved u32; it has no
// time field of its own, so week and seconds come from the (short) header.
CorrImu decode_corrimu(Bytes b, bool short_form, const Header& h) {
  CorrImu c;
  std::size_t at = 0;
  if (short_form) {
    c.imu_data_count = u32(b, 0);
    c.week = h.week;
    c.seconds = static_cast<double>(h.ms_of_week) * 1e-3;
    at = 4;
  } else {
    c.week = u32(b, 0);
    c.seconds = f64(b, 4);
    at = 12;
  }
  c.pitch_rate = f64(b, at);
  c.roll_rate = f64(b, at + 8);
  c.yaw_rate = f64(b, at + 16);
  c.lateral_acc = f64(b, at + 24);
  c.longitudinal_acc = f64(b, at + 32);
  c.vertical_acc = f64(b, at + 40);
  return c;
}

BestPos decode_bestpos(Bytes b) {
  BestPos p;
  p.solution_status = u32(b, 0);
  p.position_type = u32(b, 4);
  p.latitude_deg = f64(b, 8);
  p.longitude_deg = f64(b, 16);
  p.height_m = f64(b, 24);
  p.undulation_m = f32(b, 32);
  p.datum = u32(b, 36);
  p.sigma = {f32(b, 40), f32(b, 44), f32(b, 48)};
  p.diff_age_s = f32(b, 56);
  p.solution_age_s = f32(b, 60);
  p.satellites_tracked = u8(b, 64);
  p.satellites_used = u8(b, 65);
  return p;
}

TimeLog decode_time(Bytes b) {
  TimeLog t;
  t.clock_status = u32(b, 0);
  t.offset_s = f64(b, 4);
  t.offset_std_s = f64(b, 12);
  t.utc_offset_s = f64(b, 20);
  t.utc_year = u32(b, 28);
  t.utc_month = u8(b, 32);
  t.utc_day = u8(b, 33);
  t.utc_hour = u8(b, 34);
  t.utc_minute = u8(b, 35);
  t.utc_ms = u32(b, 36);
  t.utc_status = u32(b, 40);
  return t;
}

std::size_t expected_body(std::uint16_t id) {
  switch (static_cast<MessageId>(id)) {
    case MessageId::kInsPva:
    case MessageId::kInsPvaS:
      return kInsPvaBody;
    case MessageId::kInsPvaX:
      return kInsPvaXBody;
    case MessageId::kInsStdev:
      return kInsStdevBody;
    case MessageId::kInsCov:
      return kInsCovBody;
    case MessageId::kCorrImuData:
      return kCorrImuDataBody;
    case MessageId::kCorrImuS:
      return kCorrImuSBody;
    case MessageId::kBestPos:
      return kBestPosBody;
    case MessageId::kTime:
      return kTimeBody;
    default:
      return 0;
  }
}

Body decode_body(const Header& h, Bytes b) {
  switch (static_cast<MessageId>(h.message_id)) {
    case MessageId::kInsPva:
    case MessageId::kInsPvaS:
      return decode_inspva(b);
    case MessageId::kInsPvaX:
      return decode_inspvax(b, h);
    case MessageId::kInsStdev:
      return decode_insstdev(b);
    case MessageId::kInsCov:
      return decode_inscov(b);
    case MessageId::kCorrImuData:
      return decode_corrimu(b, false, h);
    case MessageId::kCorrImuS:
      return decode_corrimu(b, true, h);
    case MessageId::kBestPos:
      return decode_bestpos(b);
    case MessageId::kTime:
      return decode_time(b);
    default:
      return std::monostate{};
  }
}

}  // namespace

void DecodeStats::count(DecodeResult r) noexcept {
  switch (r) {
    case DecodeResult::kOk:
      ++ok;
      break;
    case DecodeResult::kUnknownMessage:
      ++unknown_message;
      break;
    case DecodeResult::kBadLength:
      ++bad_length;
      break;
    case DecodeResult::kBadField:
      ++bad_field;
      break;
  }
}

DecodeResult decode_binary(const Frame& frame, Message& out) noexcept {
  const std::size_t want = expected_body(frame.message_id);
  if (want == 0) {
    return DecodeResult::kUnknownMessage;
  }
  // Newer firmware may append fields; a shorter body than the layout is corrupt.
  if (frame.body.size() < want) {
    return DecodeResult::kBadLength;
  }
  out.header = decode_header(frame);
  out.body = decode_body(out.header, frame.body);
  return DecodeResult::kOk;
}

DecodeResult decode(const Frame& frame, Message& out) noexcept {
  if (frame.format == FrameFormat::kAsciiLong || frame.format == FrameFormat::kAsciiShort) {
    return decode_ascii(frame, out);
  }
  return decode_binary(frame, out);
}

}  // namespace terrastat::hal::novatel
